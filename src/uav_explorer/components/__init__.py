"""Each node's work without ROS: its parameters (``PARAMS``), the object it builds from them, and the
steps it takes on each input. A ROS node (uav_explorer.ros.nodes) is an adapter over its component, and
the in-process engine (uav_explorer.engine) calls the same components directly: one factory per
component, so the two cannot drift.
"""
