"""Node parameters with one default each, read and checked once at start.

A node lists what it reads in a `Spec`: each `Param` has a name (nested names with '/', as
`~sensor_model/hit`), a type, a one-line meaning with its unit, and what it accepts. The values
that apply when nobody sets one live in the node's YAML in config/ and nowhere else — not in the
code, the docstrings or docs/nodes.md (whose parameter table is generated from the Specs and the
YAMLs; a unit test holds all three together). `Spec.read` takes each value from the parameter
server, else from the YAML, converts and checks it, and raises one `ParamError` naming the
parameter and the reason, which the node turns into a single fatal line.

ROS-free: the node passes in how to get a parameter.
"""
import math
import numbers

import yaml

#: returned by a getter for a parameter that is not set
MISSING = object()


class ParamError(ValueError):
    """A parameter is missing, of the wrong type or out of range; the message names it."""


class Param:
    """One parameter.

    Args:
        name (str): private name without '~', nested with '/' ('sensor_model/hit').
        kind (type): float, int, bool, str, list or dict. An int is accepted for a float.
        doc (str): what it means, with its unit in brackets.
        check (callable): value -> reason (str) why it is refused, or None. See the helpers below.
        optional (bool): it may be left unset (no default in the YAML); it then reads as None.
    """

    def __init__(self, name, kind, doc, check=None, optional=False):
        if kind not in (float, int, bool, str, list, dict):
            raise TypeError('Param %s: unsupported kind %r' % (name, kind))
        self.name, self.kind, self.doc, self.check, self.optional = name, kind, doc, check, optional

    def convert(self, value):
        """The value as this parameter's kind, checked; raises ParamError naming the parameter."""
        if self.kind is float:
            ok = isinstance(value, numbers.Real) and not isinstance(value, bool)
            value = float(value) if ok else value
        elif self.kind is int:
            ok = isinstance(value, numbers.Integral) and not isinstance(value, bool)
            value = int(value) if ok else value
        else:
            ok = isinstance(value, self.kind)
        if not ok:
            raise ParamError('~%s: expected %s, got %r (%s)' % (self.name, KIND_NAMES[self.kind], value,
                                                               type(value).__name__))
        if self.kind is float and math.isnan(value):
            raise ParamError('~%s: expected a number, got NaN' % self.name)
        reason = self.check(value) if self.check else None
        if reason:
            raise ParamError('~%s: %s, got %r' % (self.name, reason, value))
        return value


KIND_NAMES = {float: 'a number', int: 'an integer', bool: 'true or false', str: 'a string',
              list: 'a list', dict: 'a mapping'}


class Spec:
    """The parameters of one node, and where their defaults are.

    Args:
        node (str): the node's name; its defaults are config/<node>.yaml.
        params (list of Param).
    """

    def __init__(self, node, params):
        self.node = node
        self.params = list(params)
        self.by_name = {p.name: p for p in self.params}
        if len(self.by_name) != len(self.params):
            raise ValueError('Spec %s: a parameter is listed twice' % node)

    @property
    def yaml_name(self):
        return '%s.yaml' % self.node

    def flatten(self, tree, where=''):
        """A nested YAML mapping as {'sensor_model/hit': 0.7, ...}, keeping dict-kind values whole.

        Raises:
            ParamError: `tree` is not a mapping (`where` names the file in the message).
        """
        if not isinstance(tree, dict):
            raise ParamError('%s: expected a mapping of parameters, got %s' % (where or self.yaml_name,
                                                                              type(tree).__name__))
        out = {}

        def walk(d, prefix):
            for k, v in d.items():
                name = prefix + str(k)
                param = self.by_name.get(name)
                if isinstance(v, dict) and not (param is not None and param.kind is dict):
                    walk(v, name + '/')
                else:
                    out[name] = v
        walk(tree, '')
        return out

    def load_defaults(self, path):
        """The flattened defaults of a YAML file; raises ParamError on a file that does not parse."""
        try:
            with open(path) as f:
                tree = yaml.safe_load(f) or {}
        except (OSError, yaml.YAMLError) as e:
            raise ParamError('defaults of %s: cannot read %s: %s' % (self.node, path, e))
        return self.flatten(tree, path)

    def problems(self, defaults):
        """What is wrong with a node's YAML: keys no Param reads, Params without a default, values
        that do not convert (a list of messages; empty when the file and the Spec agree)."""
        out = ['%s: %s is not a parameter of %s' % (self.yaml_name, k, self.node)
               for k in defaults if k not in self.by_name]
        for p in self.params:
            if p.name not in defaults:
                if not p.optional:
                    out.append('%s: no default for ~%s' % (self.yaml_name, p.name))
                continue
            try:
                p.convert(defaults[p.name])
            except ParamError as e:
                out.append('%s: default %s' % (self.yaml_name, e))
        return out

    def read(self, get, defaults):
        """Every parameter's value: `get(name)` (MISSING when unset), else the default.

        Args:
            get (callable): name -> value or MISSING.
            defaults (dict): flattened defaults (`load_defaults`).

        Returns:
            dict: name -> converted value (None for an optional one left unset).

        Raises:
            ParamError: the first parameter that is refused, with the reason.
        """
        values = {}
        for p in self.params:
            v = get(p.name)
            if v is MISSING:
                v = defaults.get(p.name, MISSING)
            if v is MISSING:
                if not p.optional:
                    raise ParamError('~%s: not set, and %s has no default for it' % (p.name, self.yaml_name))
                values[p.name] = None
                continue
            values[p.name] = p.convert(v)
        return values

    def unknown(self, names):
        """Of the node's private parameter names (without '~', nested with '/'), those no Param
        reads — a typo in a user's YAML, reported as a warning by the node."""
        out = []
        for n in names:
            if n in self.by_name:
                continue
            if any(p.kind is dict and n.startswith(p.name + '/') for p in self.params):
                continue
            out.append(n)
        return sorted(out)


# -- checks: each returns None for an accepted value, else the reason ------------------------------

def positive(v):
    return None if v > 0 else 'must be > 0'


def non_negative(v):
    return None if v >= 0 else 'must be >= 0'


def probability(v):
    return None if 0.0 < v < 1.0 else 'must be a probability strictly between 0 and 1'


def one_of(*choices):
    def check(v):
        return None if v in choices else 'must be one of %s' % ', '.join(repr(c) for c in choices)
    return check


def between(lo, hi):
    def check(v):
        return None if lo <= v <= hi else 'must be between %g and %g' % (lo, hi)
    return check


def at_least(lo):
    def check(v):
        return None if v >= lo else 'must be >= %g' % lo
    return check


def vector3(v):
    if len(v) != 3 or not all(isinstance(x, numbers.Real) and not isinstance(x, bool) for x in v):
        return 'must be a list of 3 numbers'
    return None


def names(v):
    return None if all(isinstance(x, str) for x in v) else 'must be a list of node names'


def seconds_by_name(v):
    for k, x in v.items():
        if not isinstance(x, numbers.Real) or isinstance(x, bool) or x < 0:
            return 'must map node names to seconds >= 0 (%s: %r)' % (k, x)
    return None


def markdown(specs, defaults):
    """The parameter table of docs/nodes.md: one row per parameter of every Spec, with its default.

    Args:
        specs (list of Spec); defaults (dict): node -> flattened defaults.
    """
    lines = ['| node | parameter | type | default | meaning |', '|---|---|---|---|---|']
    for spec in specs:
        d = defaults[spec.node]
        for p in spec.params:
            value = '(unset)' if p.name not in d else '`%s`' % format_value(d[p.name])
            lines.append('| `%s` | `~%s` | %s | %s | %s |' % (spec.node, p.name, p.kind.__name__, value,
                                                             p.doc.replace('|', '\\|')))
    return '\n'.join(lines) + '\n'


def format_value(v):
    if isinstance(v, bool):
        return 'true' if v else 'false'
    if isinstance(v, str):
        return v if v else "''"
    if isinstance(v, (list, dict)):
        return yaml.safe_dump(v, default_flow_style=True).strip()
    return repr(v)
