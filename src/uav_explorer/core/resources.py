"""Where the package's files are: config/, urdf/, worlds — found with rospkg.

In the source and devel spaces the package folder is the checkout; after `catkin_make install` it
is `share/uav_explorer` of the install space, while the Python code sits in
`lib/python3/dist-packages`. Walking up from ``__file__`` finds the checkout in the first case
only, so every lookup goes through ROS_PACKAGE_PATH, as `$(find uav_explorer)` in a launch file does.
"""
import os

import rospkg

PACKAGE = 'uav_explorer'


class ResourceError(RuntimeError):
    """The package, or a file it ships, cannot be found."""


_root = None


def package_dir():
    """The package folder (the checkout, or share/uav_explorer in an install space).

    Raises:
        ResourceError: uav_explorer is not on ROS_PACKAGE_PATH (no workspace sourced).
    """
    global _root
    if _root is None:
        try:
            _root = rospkg.RosPack().get_path(PACKAGE)
        except rospkg.ResourceNotFound:
            raise ResourceError('package %s not found on ROS_PACKAGE_PATH (%r): source a workspace '
                                'that holds it (devel/setup.bash or install/setup.bash)'
                                % (PACKAGE, os.environ.get('ROS_PACKAGE_PATH', '')))
    return _root


def path(*parts):
    """The absolute path of a file or folder of the package, e.g. path('config', 'sim.yaml')."""
    return os.path.join(package_dir(), *parts)


def config(name):
    """config/<name>: a node's YAML ('sim.yaml'), a claims file, the worlds folder ('worlds')."""
    return path('config', name)
