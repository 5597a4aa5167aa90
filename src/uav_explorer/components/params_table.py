"""The parameter table of docs/nodes.md, made from every node's PARAMS and config/<node>.yaml.

    python -m uav_explorer.components.params_table            # print it
    python -m uav_explorer.components.params_table --check docs/nodes.md

With --check it exits 1 when the table between docs/nodes.md's `<!-- params:begin -->` and
`<!-- params:end -->` markers differs from what it would print (test_params runs this check).
"""
import argparse
import importlib
import sys

from uav_explorer.core import params, resources

#: every node of the package, in the order of the node table of docs/nodes.md
NODES = ('sim', 'laser_to_cloud', 'octomap_server', 'occupancy_grid', 'astar_planner', 'nbv_planner', 'controller',
         'experiment_monitor')
BEGIN, END = '<!-- params:begin -->', '<!-- params:end -->'


def specs():
    """Each node's Spec, from its component: uav_explorer.components.<node>.PARAMS."""
    return [importlib.import_module('uav_explorer.components.' + n).PARAMS for n in NODES]


def table():
    all_specs = specs()
    defaults = {s.node: s.load_defaults(resources.config(s.yaml_name)) for s in all_specs}
    return params.markdown(all_specs, defaults)


def readme_table(text):
    """The text between the markers (of docs/nodes.md), or None without them."""
    if BEGIN not in text or END not in text:
        return None
    return text.split(BEGIN, 1)[1].split(END, 1)[0].strip('\n') + '\n'


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--check', metavar='FILE', help='compare with the table in this file instead of printing')
    a = ap.parse_args(argv)
    made = table()
    if not a.check:
        sys.stdout.write(made)
        return 0
    with open(a.check) as f:
        have = readme_table(f.read())
    if have is None:
        print('%s: no %s ... %s section' % (a.check, BEGIN, END))
        return 1
    if have != made:
        print('%s: the parameter table differs from the nodes\' PARAMS and config/*.yaml; regenerate it with '
              'python -m uav_explorer.components.params_table' % a.check)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
