"""summary.json says which cluttered-world settings (brake:=true) a trial ran with, and a trial of the
paper's law says none: its summary stays as docs/reproduction recorded it."""
import yaml

from uav_explorer import resources
from uav_explorer.nodes.experiment_monitor import cluttered_settings


def server(brake):
    """The parameter server as experiment.launch fills it: each node's YAML under its name, with the
    *_brake.yaml overlays on top when ``brake`` (as mapping.launch and planning.launch load them)."""
    tree = {}
    for node in ('controller', 'occupancy_grid', 'nbv_planner'):
        files = [node + '.yaml'] + ([node + '_brake.yaml'] if brake else [])
        block = tree.setdefault(node, {})
        for f in files:
            for key, value in (yaml.safe_load(open(resources.config(f))) or {}).items():
                if isinstance(value, dict):
                    block.setdefault(key, {}).update(value)
                else:
                    block[key] = value

    def get_param(name, default):
        node = tree
        for part in name.split('/'):
            if not isinstance(node, dict) or part not in node:
                return default
            node = node[part]
        return node
    return get_param


def test_the_paper_law_says_nothing_so_its_summaries_keep_their_keys():
    for strategy in ('predefined', 'random_walk', 'frontier', 'frontier_random', 'view_gain'):
        assert cluttered_settings(server(brake=False), strategy) == {}


def test_brake_true_names_every_setting_it_changed_with_its_value():
    said = cluttered_settings(server(brake=True), 'frontier_random')
    assert said == {'brake_speed': 0.8, 'brake_decel': 2.0, 'surface_reach': 0.2, 'visit_radius': 0.3}


def test_a_strategy_without_visit_radius_is_not_said_to_have_one():
    for strategy in ('random_walk', 'view_gain', 'my_module:MyStrategy'):
        said = cluttered_settings(server(brake=True), strategy)
        assert 'visit_radius' not in said
        assert said['surface_reach'] == 0.2
