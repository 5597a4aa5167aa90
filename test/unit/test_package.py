"""What a ROS user's tools rely on: the octomap_msgs definitions are upstream's (the MD5 sums that
upstream's generated code carries), and package.xml declares every third-party module the code
imports."""
import ast
import os
import re
import sys
import xml.etree.ElementTree as ET

from uav_explorer.core import resources

#: the MD5 sums in upstream octomap_msgs 0.3's generated code (rosserial's ros_lib headers of it carry
#: them too): a subscriber or a service client built against upstream talks to ours
UPSTREAM_MD5 = {'msg/Octomap': '9a45536b45c5e409cd49f04bb2d9999f',
                'msg/OctomapWithPose': '20b380aca6a508a657e95526cddaf618',
                'srv/GetOctomapRequest': 'd41d8cd98f00b204e9800998ecf8427e',
                'srv/GetOctomapResponse': 'be9d2869d24fe40d6bc21ac21f6bb2c5',
                'srv/BoundingBoxQueryRequest': '93aa3d73b866f04880927745f4aab303',
                'srv/BoundingBoxQueryResponse': 'd41d8cd98f00b204e9800998ecf8427e'}

#: a module the code imports -> how package.xml declares it: a key of a <*depend> element, or
#: 'pip:NAME' for a comment naming the pip package where rosdep has no key
DECLARED_AS = {'numpy': 'python3-numpy', 'scipy': 'python3-scipy', 'matplotlib': 'python3-matplotlib',
               'cv2': 'python3-opencv', 'skimage': 'python3-skimage', 'numba': 'python3-numba',
               'pybullet': 'python3-pybullet-pip', 'pybullet_data': 'python3-pybullet-pip', 'trimesh': 'python3-trimesh-pip', 'yaml': 'python3-yaml',
               'rospkg': 'python3-rospkg', 'octomap': 'pip:octomap-python', 'dask': 'pip:dask',
               'distributed': 'pip:distributed', 'elkai': 'pip:elkai', 'ortools': 'pip:ortools',
               'cryptography': 'python3-cryptography',
               'rospy': 'rospy', 'roslaunch': 'roslaunch', 'rosbag': 'rosbag', 'tf2_ros': 'tf2_ros',
               'tf2_py': 'tf2_py', 'genpy': 'rospy', 'rosgraph': 'rosgraph'}
MESSAGE_PACKAGES = ('std_msgs', 'geometry_msgs', 'nav_msgs', 'sensor_msgs', 'std_srvs', 'visualization_msgs',
                    'rosgraph_msgs', 'tf2_msgs', 'octomap_msgs')


def test_the_octomap_messages_are_upstreams_on_the_wire():
    import octomap_msgs.msg
    import octomap_msgs.srv
    for name, md5 in UPSTREAM_MD5.items():
        kind, cls = name.split('/')
        mod = octomap_msgs.msg if kind == 'msg' else octomap_msgs.srv
        assert getattr(mod, cls)._md5sum == md5, name
        assert getattr(mod, cls)._type == 'octomap_msgs/' + cls.replace('Request', '').replace('Response', '') + \
            ('Request' if cls.endswith('Request') else 'Response' if cls.endswith('Response') else '')


def declared():
    root = resources.package_dir()
    text = open(os.path.join(root, 'package.xml')).read()
    keys = {e.text.strip() for e in ET.fromstring(text) if e.tag.endswith('depend')}
    return keys | {'pip:' + m for m in re.findall(r'<!-- pip: ([A-Za-z0-9_.-]+)', text)}


def third_party_imports():
    root = resources.package_dir()
    files = [os.path.join(d, f) for d, _, fs in os.walk(os.path.join(root, 'src')) for f in fs if f.endswith('.py')]
    files += [os.path.join(root, 'scripts', f) for f in os.listdir(os.path.join(root, 'scripts'))]
    found = {}
    for path in files:
        tree = ast.parse(open(path).read(), path)
        for node in ast.walk(tree):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module else [])
            for n in names:
                top = n.split('.')[0]
                if top in sys.stdlib_module_names or top in ('uav_explorer', '__future__'):
                    continue
                found.setdefault(top, os.path.relpath(path, root))
    return found


def test_every_third_party_module_the_code_imports_is_declared_in_package_xml():
    keys = declared()
    missing = []
    for module, where in sorted(third_party_imports().items()):
        key = module if module in MESSAGE_PACKAGES else DECLARED_AS.get(module)
        if key is None:
            missing.append('%s (imported in %s): add it to package.xml and to DECLARED_AS here' % (module, where))
        elif key not in keys:
            missing.append('%s (imported in %s): package.xml does not declare %s' % (module, where, key))
    assert not missing, '\n'.join(missing)


def test_the_pinned_requirements_are_the_pip_packages_package_xml_names():
    root = resources.package_dir()
    pins = {line.split('==')[0].strip().lower() for line in open(os.path.join(root, 'requirements.txt'))
            if '==' in line and not line.lstrip().startswith('#')}
    for key in declared():
        if key.startswith('pip:'):
            assert key[4:].lower() in pins, '%s is declared but not pinned in requirements.txt' % key
