"""The launch interface of a trial: the arguments experiment.launch declares, with their defaults and
meanings, read from the launch file itself — the one place of those defaults, which the trial command,
the sweep and the Makefile follow (a unit test holds the other launch files and the nodes' YAMLs to
them). ROS-free (the XML is read with the standard library; the file is found with rospkg).
"""
import collections
import difflib
import xml.etree.ElementTree as ET

from uav_explorer.core import resources

#: One declared argument: its default (None: required) and its doc string.
Arg = collections.namedtuple('Arg', 'default doc')

_cache = {}


def declared(launch='experiment.launch'):
    """The arguments a launch file of the package declares (not the ones it sets with ``value=``).

    Returns:
        collections.OrderedDict: name -> Arg, in the file's order.

    Raises:
        resources.ResourceError: no package; OSError, ET.ParseError: the file cannot be read.
    """
    if launch not in _cache:
        root = ET.parse(resources.path('launch', launch)).getroot()
        out = collections.OrderedDict()
        for arg in root.findall('arg'):
            if 'value' in arg.attrib:
                continue
            out[arg.attrib['name']] = Arg(arg.attrib.get('default'), arg.attrib.get('doc', ''))
        _cache[launch] = out
    return _cache[launch]


def defaults(launch='experiment.launch'):
    """name -> default string of every declared argument that has one."""
    return {k: a.default for k, a in declared(launch).items() if a.default is not None}


def nearest(name, names):
    """The declared name a misspelled `name` most likely meant, or None."""
    close = difflib.get_close_matches(name, list(names), n=1, cutoff=0.6)
    return close[0] if close else None
