"""summary.json says which cluttered-world settings (brake:=true) a trial ran with, and a trial of the
paper's law says none: its summary stays as docs/reproduction recorded it."""
from uav_explorer.core import resources
from uav_explorer.components import params_table
import pytest

from uav_explorer.components.experiment_monitor import cluttered_settings, variant_settings

SPECS = {s.node: s for s in params_table.specs()}


def server(brake):
    """The parameter server as experiment.launch fills it: each node's YAML under its name, with the
    *_brake.yaml overlays on top when ``brake`` (as mapping.launch and planning.launch load them)."""
    flat = {}
    for node in ('controller', 'occupancy_grid', 'nbv_planner'):
        spec = SPECS[node]
        for f in [spec.yaml_name] + ([node + '_brake.yaml'] if brake else []):
            flat.update({node + '/' + k: v for k, v in spec.load_defaults(resources.config(f)).items()})
    return lambda name, default: flat.get(name, default)


def test_the_paper_law_says_nothing_so_its_summaries_keep_their_keys():
    for strategy in ('predefined', 'random_walk', 'frontier', 'frontier_random', 'view_gain'):
        assert cluttered_settings(server(brake=False), strategy) == {}


def test_brake_true_names_every_setting_it_changed_with_its_value():
    said = cluttered_settings(server(brake=True), 'frontier_random')
    assert said == {'brake_speed': 0.8, 'brake_decel': 2.0, 'brake_sideways': 0.1, 'surface_reach': 0.2,
                    'known_below': 0.2, 'visit_radius': 0.3}


def test_a_strategy_without_visit_radius_is_not_said_to_have_one():
    for strategy in ('random_walk', 'view_gain', 'my_module:MyStrategy'):
        said = cluttered_settings(server(brake=True), strategy)
        assert 'visit_radius' not in said
        assert said['surface_reach'] == 0.2


def test_a_trial_with_nbv_params_says_them_and_one_without_says_nothing(tmp_path):
    assert variant_settings('') == {}
    variant = tmp_path / 'low.yaml'
    variant.write_text('view_gain:\n  heights: [0.5, 1.0, 2.0]   # [m]\n')
    assert variant_settings(str(variant)) == {'nbv_params': {'view_gain': {'heights': [0.5, 1.0, 2.0]}}}


@pytest.mark.parametrize('text', [None, '- 0.5\n', 'view_gain: [\n'])
def test_an_nbv_params_file_that_is_not_a_mapping_is_named(tmp_path, text):
    variant = tmp_path / 'low.yaml'
    if text is not None:
        variant.write_text(text)
    with pytest.raises(ValueError, match='~nbv_params: .*low.yaml'):
        variant_settings(str(variant))


def nobody_set(name, default):
    """The parameter server of a trial started without any override: every node reads its defaults."""
    return default


def test_a_cluttered_world_flies_with_its_settings_without_a_flag_and_the_paper_rooms_without_them():
    from uav_explorer.core.world import load_world
    for name in ('office', 'warehouse', 'pillar_hall', 'pillars_and_boxes'):
        said = cluttered_settings(nobody_set, 'frontier', load_world(name), 'auto')
        assert said == {'brake_speed': 0.8, 'brake_decel': 2.0, 'brake_sideways': 0.1, 'surface_reach': 0.2,
                        'known_below': 0.2, 'visit_radius': 0.3}, name
    for name in ('single_target', 'multiple_targets'):
        assert cluttered_settings(nobody_set, 'frontier', load_world(name), 'auto') == {}, name


def test_brake_overrides_the_world_either_way():
    from uav_explorer.core.world import load_world
    assert cluttered_settings(nobody_set, 'frontier', load_world('office'), 'false') == {}
    assert cluttered_settings(nobody_set, 'frontier', load_world('single_target'), 'true')['brake_speed'] == 0.8
    assert cluttered_settings(nobody_set, 'frontier', load_world('single_target'), True)['surface_reach'] == 0.2


def test_a_value_the_user_set_wins_over_the_cluttered_default():
    from uav_explorer.core.world import load_world
    said = cluttered_settings(lambda n, d: 1.2 if n == 'controller/brake_speed' else d, 'frontier',
                              load_world('office'), 'auto')
    assert said['brake_speed'] == 1.2


def test_the_components_read_the_overlay_only_in_a_cluttered_world():
    from uav_explorer.components import config, controller, occupancy_grid
    from uav_explorer.core.world import load_world
    office, room = load_world('office'), load_world('single_target')
    assert config.read(controller.PARAMS, world=office)['brake_speed'] == 0.8
    assert config.read(controller.PARAMS, world=room)['brake_speed'] == 0.0
    assert config.read(occupancy_grid.PARAMS, world=office, brake='false')['surface_reach'] == 0.0
    assert config.read(occupancy_grid.PARAMS, world=office)['known_below'] == 0.2
    assert config.read(occupancy_grid.PARAMS, world=room)['known_below'] == 0.0
    with pytest.raises(ValueError, match='~brake: must be auto, true or false'):
        config.read(controller.PARAMS, world=office, brake='sometimes')
