"""Strategies by name and from outside the package (module:Class), including the README's example."""
import os
import re
import sys

import numpy as np
import pytest

from uav_explorer.planning.view import make_view

from uav_explorer.core import params, resources

from uav_explorer.planning import registry
from uav_explorer.planning.explorer import Goal
from uav_explorer.core.status import FREE, UNKNOWN


class Hover:
    """A strategy kept in a test module: always the Region it stands in, one up."""
    PARAMS = [params.Param('up', int, 'Regions up', params.at_least(1))]

    @classmethod
    def from_params(cls, p, rng, world):
        return cls(p['up'])

    def __init__(self, up):
        self.up = up

    def choose(self, view):
        x, y, z = view.current
        return (x, y, z + self.up)


class NoChoose:
    pass


def view(shape=(6, 6, 4), unknown_corner=True):
    status = np.full(shape, FREE, dtype=np.uint8)
    if unknown_corner:
        status[4:, 4:, :] = UNKNOWN
    passable = status == FREE
    return make_view(status, np.zeros(shape, bool), passable, (1, 1, 1), np.zeros(3), 1.0,
                         bounds=(np.zeros(3), np.array(shape, float)))


def test_a_strategy_in_a_test_module_loads_by_module_and_class():
    cls = registry.get('test_registry:Hover')
    assert cls is Hover and registry.block_name(cls) == 'hover'
    values = registry.read_block(cls, lambda n: 2 if n == 'up' else params.MISSING, {})
    s = registry.build('test_registry:Hover', values, np.random.default_rng(0), None)
    assert s.choose(view()) == (1, 1, 3)
    with pytest.raises(params.ParamError, match='~hover/up: must be >= 1, got 0'):
        registry.read_block(cls, lambda n: 0, {})


def test_what_cannot_be_used_is_refused_naming_it():
    with pytest.raises(registry.StrategyError, match="module 'no_such_module' does not import"):
        registry.get('no_such_module:Mine')
    with pytest.raises(registry.StrategyError, match="module 'test_registry' has no 'Missing'"):
        registry.get('test_registry:Missing')
    with pytest.raises(registry.StrategyError, match='NoChoose has no choose'):
        registry.get('test_registry:NoChoose')
    with pytest.raises(registry.StrategyError, match='registered are predefined, random_walk, frontier, frontier_random'):
        registry.get('zigzag')


def test_registering_a_name_twice_or_a_class_without_choose_fails():
    with pytest.raises(ValueError, match='registered twice'):
        registry.register('frontier')(Hover)
    with pytest.raises(TypeError, match='no choose'):
        registry.register('nothing')(NoChoose)
    assert 'nothing' not in registry.names()


def test_the_readme_example_strategy_runs(tmp_path, monkeypatch):
    with open(os.path.join(resources.package_dir(), 'README.md')) as f:
        text = f.read()
    code = re.search(r'```python\n(.*?class MostUnknown:.*?)```', text, re.S).group(1)
    assert len(code.strip().splitlines()) <= 40
    (tmp_path / 'readme_strategy.py').write_text(code)
    monkeypatch.syspath_prepend(str(tmp_path))
    cls = registry.get('readme_strategy:MostUnknown')
    s = registry.build('readme_strategy:MostUnknown', registry.read_block(cls, lambda n: 8.0, {}), None, None)
    goal = s.choose(view())
    assert isinstance(goal, Goal)
    # (3, 4, 1) and (4, 3, 1) touch 6 Unknown Regions each, the most; argmax takes the first in C order
    assert (goal.x, goal.y, goal.z) == (3.5, 4.5, 1.5)
    assert goal.yaw == pytest.approx(np.arctan2(3.0 - 4.5, 3.0 - 3.5))  # faces the middle of the room
    assert s.choose(view(unknown_corner=False)) is None
    sys.modules.pop('readme_strategy', None)
