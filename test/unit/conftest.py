"""Fixtures shared by the unit tests."""
import pytest

from uav_explorer.evaluation import scoring
from uav_explorer.core.world import load_world


@pytest.fixture(scope='session')
def single():
    """The single_target world."""
    return load_world('single_target')


@pytest.fixture(scope='session')
def scorer(single):
    """A grid-path Scorer of single_target (built once: 1-2 s)."""
    return scoring.Scorer(single)
