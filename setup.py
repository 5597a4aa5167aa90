# Only for catkin: `catkin_python_setup()` installs src/uav_explorer. Do not run directly.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=['uav_explorer', 'uav_explorer.nodes', 'uav_explorer.sim'],
                                 package_dir={'': 'src'}))
