# Only for catkin: `catkin_python_setup()` installs src/uav_explorer. Do not run directly.
from setuptools import find_packages, setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=find_packages('src'),
                                 package_dir={'': 'src'}))
