"""One default per parameter: config/<node>.yaml, the nodes' PARAMS and docs/nodes.md agree; bad values
are refused naming the parameter."""
import glob
import os

import pytest

from uav_explorer.core import params, resources
from uav_explorer.components import params_table


SPECS = {s.node: s for s in params_table.specs()}


def test_every_node_config_is_a_spec():
    yamls = {os.path.basename(p)[:-len('.yaml')] for p in glob.glob(resources.config('*.yaml'))}
    yamls.discard('paper_table2')  # the report's claims, not a node's parameters
    yamls.discard('view_gain_claims')  # the same, of the view_gain study
    yamls -= {n for n in yamls if n.endswith('_brake')}  # overlays for brake:=true (test below)
    yamls.discard('dask')  # Dask's own settings for the sweep's cluster (Dask reads it, not a node)
    assert yamls == set(SPECS), 'config/*.yaml without a node, or a node without a YAML'


@pytest.mark.parametrize('node', sorted(SPECS))
def test_yaml_keys_are_read_and_defaults_are_valid(node):
    spec = SPECS[node]
    defaults = spec.load_defaults(resources.config(spec.yaml_name))
    assert spec.problems(defaults) == []
    # and the node reads what the YAML says when nothing else is set
    values = spec.read(lambda name: params.MISSING, defaults)
    for name, v in defaults.items():
        assert values[name] == v


@pytest.mark.parametrize('overlay', sorted(os.path.basename(p) for p in glob.glob(resources.config('*_brake.yaml'))))
def test_brake_overlays_set_valid_parameters_of_their_node(overlay):
    spec = SPECS[overlay[:-len('_brake.yaml')]]
    defaults = spec.load_defaults(resources.config(spec.yaml_name))
    over = spec.load_defaults(resources.config(overlay))
    assert over, overlay
    assert set(over) <= set(defaults), '%s sets what %s does not have' % (overlay, spec.yaml_name)
    assert spec.problems(dict(defaults, **over)) == []
    assert all(over[k] != defaults[k] for k in over), 'an overlay key that changes nothing'


def test_the_parameter_table_of_docs_nodes_md_matches():
    page = os.path.join(resources.package_dir(), 'docs', 'nodes.md')
    assert params_table.main(['--check', page]) == 0, 'regenerate with python -m uav_explorer.components.params_table'


def test_problems_name_a_stray_key_a_missing_default_and_a_bad_value():
    spec = params.Spec('n', [params.Param('rate', float, '[Hz]', params.positive),
                             params.Param('mode', str, 'x', params.one_of('a', 'b')),
                             params.Param('extra', int, 'y', optional=True)])
    out = spec.problems(spec.flatten({'rate': -1, 'typo': 3}))
    assert out == ['n.yaml: typo is not a parameter of n', 'n.yaml: default ~rate: must be > 0, got -1.0',
                   'n.yaml: no default for ~mode']


def test_read_prefers_the_server_and_converts_ints_for_floats():
    spec = params.Spec('n', [params.Param('rate', float, '[Hz]', params.positive),
                             params.Param('sensor_model/hit', float, 'p', params.probability),
                             params.Param('lag', dict, 's', params.seconds_by_name),
                             params.Param('bbx', list, 'm', params.vector3, optional=True)])
    defaults = spec.flatten({'rate': 20.0, 'sensor_model': {'hit': 0.7}, 'lag': {'octomap_server': 2.0}})
    assert defaults == {'rate': 20.0, 'sensor_model/hit': 0.7, 'lag': {'octomap_server': 2.0}}
    server = {'rate': 5}
    got = spec.read(lambda n: server.get(n, params.MISSING), defaults)
    assert got == {'rate': 5.0, 'sensor_model/hit': 0.7, 'lag': {'octomap_server': 2.0}, 'bbx': None}
    assert isinstance(got['rate'], float)


@pytest.mark.parametrize('node,name,value,message', [
    ('octomap_server', 'insert_batch', 300, '~insert_batch: must be between 1 and 255, got 300'),
    ('octomap_server', 'insert_batch', 2.5, '~insert_batch: expected an integer, got 2.5 (float)'),
    ('controller', 'lookahead', -1.0, '~lookahead: must be >= 0, got -1.0'),
    ('controller', 'yaw_mode', 'spin', "~yaw_mode: must be one of 'hold', 'travel', got 'spin'"),
    ('controller', 'rate', 'fast', "~rate: expected a number, got 'fast' (str)"),
    ('sim', 'seed', 'abc', "~seed: expected an integer, got 'abc' (str)"),
    ('sim', 'duration', -5, '~duration: must be >= 0, got -5.0'),
    ('sim', 'lag', {'octomap_server': -1}, '~lag: must map node names to seconds >= 0 (octomap_server: -1)'),
    ('sim', 'gui', 'yes', "~gui: expected true or false, got 'yes' (str)"),
    ('nbv_planner', 'frontier_random/sigma', -1.0, '~frontier_random/sigma: must be >= 0, got -1.0'),
    ('nbv_planner', 'strategy', '', '~strategy: must name a strategy (registered, or module:Class)'),
    ('occupancy_grid', 'sensor_model/hit', 1.5, '~sensor_model/hit: must be a probability strictly between 0 and 1'),
    ('octomap_server', 'bbx_min', [0, 1], '~bbx_min: must be a list of 3 numbers, got [0, 1]'),
    ('experiment_monitor', 'duration', 0, '~duration: must be > 0, got 0.0'),
    ('laser_to_cloud', 'tf_timeout', float('nan'), '~tf_timeout: expected a number, got NaN'),
])
def test_bad_values_are_refused_naming_the_parameter(node, name, value, message):
    spec = SPECS[node]
    defaults = spec.load_defaults(resources.config(spec.yaml_name))
    with pytest.raises(params.ParamError) as e:
        spec.read(lambda n: value if n == name else params.MISSING, defaults)
    assert str(e.value).startswith(message)


def test_unknown_names_are_the_typos():
    spec = SPECS['sim']
    assert spec.unknown(['seed', 'laser/rate', 'lag/octomap_server', 'lag/anyone', 'laser/rat', 'sede']) == \
        ['laser/rat', 'sede']


def test_a_yaml_that_is_not_a_mapping_is_refused(tmp_path):
    f = tmp_path / 'x.yaml'
    f.write_text('- a\n- b\n')
    with pytest.raises(params.ParamError, match='expected a mapping of parameters, got list'):
        SPECS['sim'].load_defaults(str(f))
    f.write_text('rate: [1,\n')
    with pytest.raises(params.ParamError, match='cannot read'):
        SPECS['sim'].load_defaults(str(f))


def test_the_node_tables_key_parameters_exist():
    """The node table of docs/nodes.md names parameters the nodes read (no stale or misspelt names)."""
    import re
    with open(os.path.join(resources.package_dir(), 'docs', 'nodes.md')) as f:
        rows = [line for line in f if line.startswith('| `') and line.count('|') == 6]
    seen = set()
    for row in rows:
        cells = [c.strip() for c in row.strip().strip('|').split('|')]
        node = cells[0].strip('`')
        if node not in SPECS or len(cells) != 5 or cells[1].startswith('`~'):  # not a row of the parameter table
            continue
        seen.add(node)
        names = SPECS[node].by_name
        for token in re.findall(r'`([^`]+)`', cells[4]):
            m = re.fullmatch(r'([\w/]*?)/?\{([\w,]+)\}', token)
            expanded = [m.group(1) + ('/' if m.group(1) else '') + k for k in m.group(2).split(',')] if m else [token]
            for name in expanded:
                if name.endswith('/*'):
                    assert any(n.startswith(name[:-1]) for n in names), (node, name)
                else:
                    assert name in names or any(n.startswith(name + '/') for n in names), (node, name)
    assert seen == set(SPECS), 'nodes missing from the node table'
