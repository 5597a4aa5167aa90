"""The built-in next-best-view strategies. Each registers itself in its own file; importing this
package registers them all, in the order shown to users (the paper's four first).

``names()`` and ``get(spec)`` are the registry's, with the built-ins registered.
"""
from uav_explorer.planning.strategies import predefined, random_walk, frontier, view_gain, nbvp, fuel  # noqa: F401 (register)
from uav_explorer.planning.registry import StrategyError, block_name, block_spec, build, get, names, read_block  # noqa: F401
