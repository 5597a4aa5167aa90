"""World files (docs/worlds.md): load, validate, and turn into world-frame triangle meshes.

ROS-free. The simulator builds its pybullet bodies from :func:`World.surfaces` and the scoring
module samples the same triangles, so what the LIDAR hits is exactly what a map is scored against.
"""
import logging
import math
import os

import numpy as np
import yaml

from uav_explorer.core import geometry, resources
LOG = logging.getLogger(__name__)

#: The keys a world file may hold, and those it must hold.
TOP_KEYS = {'name', 'bounds', 'start', 'takeoff_height', 'room', 'objects', 'cluttered'}
TOP_REQUIRED = {'name', 'bounds', 'start'}
ROOM_KEYS = {'height', 'thickness'}
OBJECT_KEYS = {'name', 'mesh', 'box', 'cylinder', 'sphere', 'position', 'rpy', 'size', 'scale', 'target'}
SHAPES = ('mesh', 'box', 'cylinder', 'sphere')
SHAPE_KEYS = {'box': {'size'}, 'cylinder': {'radius', 'height'}, 'sphere': {'radius'}}

#: Half the quadrotor's width [m]: a start closer than this to an obstacle is inside it.
QUADROTOR_RADIUS = 0.25
CYLINDER_SEGMENTS = 48
SPHERE_SUBDIVISIONS = 3


class WorldError(ValueError):
    """A world file that cannot be used; the message names the file, the key and the reason."""

    def __init__(self, path, key, reason):
        super().__init__('%s: %s: %s' % (path, key, reason))
        self.path, self.key, self.reason = path, key, reason


class Surface:
    """A world-frame triangle mesh.

    Attributes:
        name (str): the object's name ('floor', 'wall_x0', 'duck', ...).
        vertices (np.ndarray): (N, 3) float64 [m], world frame.
        faces (np.ndarray): (M, 3) int32 vertex indices.
        target (bool): counts for target_completeness.
        kind (str): 'floor', 'wall' or the object's shape.
    """

    def __init__(self, name, vertices, faces, target=False, kind='mesh'):
        self.name = name
        self.vertices = np.asarray(vertices, dtype=np.float64)
        self.faces = np.asarray(faces, dtype=np.int32)
        self.target = bool(target)
        self.kind = kind

    @property
    def triangles(self):
        """np.ndarray: (M, 3, 3) triangle corners [m]."""
        return self.vertices[self.faces]

    def aabb(self):
        """Returns (lo, hi): (3,) world-frame axis-aligned bounds [m]."""
        return self.vertices.min(axis=0), self.vertices.max(axis=0)


class World:
    """A validated world (see docs/worlds.md for the file format).

    Attributes:
        path (str): the file it came from.
        name (str): the world's name.
        bounds_min, bounds_max (np.ndarray): (3,) the map volume [m].
        start (np.ndarray): (3,) spawn point of the quadrotor's base [m], yaw 0.
        takeoff_height (float): [m].
        room (dict or None): {'height', 'thickness'} [m], walls along the bounds' x/y edges.
        objects (list of dict): validated objects, with 'shape' set to one of SHAPES.
        cluttered (bool): a trial here flies with the cluttered-world settings (see :attr:`cluttered`).
    """

    def __init__(self, path, name, bounds_min, bounds_max, start, takeoff_height, room, objects, cluttered=None):
        self.path = path
        self.name = name
        self.bounds_min = np.asarray(bounds_min, dtype=np.float64)
        self.bounds_max = np.asarray(bounds_max, dtype=np.float64)
        self.start = np.asarray(start, dtype=np.float64)
        self.takeoff_height = float(takeoff_height)
        self.room = room
        self.objects = objects
        self._cluttered = cluttered
        self._surfaces = None

    @property
    def cluttered(self):
        """bool: whether trials here fly with the cluttered-world settings (the controller's brake, the
        planner kept off unseen surfaces, frontiers arrived at counted as visited; config/*_brake.yaml).
        The file's ``cluttered`` key says it; without one, a world with any object that is not a target
        is cluttered, so the paper's rooms (targets only) keep the paper's law and a new world of
        obstacles flies safely without a flag."""
        if self._cluttered is not None:
            return self._cluttered
        return any(not o['target'] for o in self.objects)

    @property
    def targets(self):
        """list of str: names of the target objects."""
        return [o['name'] for o in self.objects if o['target']]

    def surfaces(self):
        """Every surface of the world, world frame: floor, walls, objects (cached).

        Returns:
            list of Surface.
        """
        if self._surfaces is None:
            self._surfaces = [floor_surface(self)] + wall_surfaces(self) + [
                object_surface(o) for o in self.objects]
        return self._surfaces

    def walls(self):
        """Returns list of (name, centre (3,), size (3,)) boxes of the room's walls [m]."""
        if not self.room:
            return []
        lo, hi = self.bounds_min, self.bounds_max
        t, h = self.room['thickness'], self.room['height']
        sx, sy = hi[0] - lo[0] + t, hi[1] - lo[1] + t
        cx, cy, z = (lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2] + h / 2
        return [('wall_x0', np.array([lo[0], cy, z]), np.array([t, sy, h])),
                ('wall_x1', np.array([hi[0], cy, z]), np.array([t, sy, h])),
                ('wall_y0', np.array([cx, lo[1], z]), np.array([sx, t, h])),
                ('wall_y1', np.array([cx, hi[1], z]), np.array([sx, t, h]))]


def worlds_dir():
    """str: the package's folder of shipped worlds (config/worlds, found with rospkg)."""
    return resources.config('worlds')


def world_names():
    """list of str: names of the worlds shipped in config/worlds, those of its sub-folders as
    ``<folder>/<name>`` (the held-out worlds: ``held_out/atrium``)."""
    names = []
    for folder, _, found in os.walk(worlds_dir()):
        rel = os.path.relpath(folder, worlds_dir())
        names += [f[:-5] if rel == '.' else '%s/%s' % (rel.replace(os.sep, '/'), f[:-5])
                  for f in found if f.endswith('.yaml')]
    return sorted(names)


def resolve(name_or_path):
    """Maps a world name (config/worlds/<name>.yaml) or a path to a file path.

    Raises:
        WorldError: neither a shipped name nor an existing file (lists the valid names).
    """
    if os.path.isfile(name_or_path):
        return os.path.abspath(name_or_path)
    candidate = os.path.join(worlds_dir(), name_or_path + '.yaml')
    if os.path.isfile(candidate):
        return os.path.abspath(candidate)
    raise WorldError(name_or_path, 'world', 'no such file and not a shipped world; valid names: %s'
                     % ', '.join(world_names()))


def shipped_name(path):
    """The name of the shipped world a world file's path names by its tail ``config/worlds/<name>.yaml``
    (a kept record's world_file, relative to the package, or a path into any copy of the package), or
    None when the tail is not that of a shipped world."""
    head, sep, name = ('/' + os.path.normpath(path).replace(os.sep, '/')).rpartition('/config/worlds/')
    if sep and name.endswith('.yaml') and name[:-5] in world_names():
        return name[:-5]
    return None


def of_summary(summary):
    """The world a trial's summary.json flew, as a name or path ``resolve`` accepts: its ``world_file`` if
    that file exists here, else the shipped world that file names (a kept record names
    ``config/worlds/<name>.yaml`` relative to the package, so a held-out world's ``held_out/atrium`` is
    found although its ``world`` says ``atrium``), else the shipped world named by ``world``.

    Raises:
        WorldError: none of these is a file here or a shipped world.
    """
    path = summary.get('world_file')
    if isinstance(path, str):
        if os.path.isabs(path) and os.path.isfile(path):
            return path
        name = shipped_name(path)
        if name is not None:
            return name
    name = summary.get('world')
    if isinstance(name, str):
        try:
            resolve(name)
            return name
        except WorldError:
            pass
    raise WorldError('summary.json', 'world', '%r (world_file %r) is neither a file here nor a shipped world; '
                     'valid names: %s' % (name, path, ', '.join(world_names())))


def load_world(name_or_path):
    """Loads and validates a world file.

    Args:
        name_or_path (str): a name in config/worlds or a path to a YAML file.

    Returns:
        World.

    Raises:
        WorldError: with the file, the key and the reason, for the first problem found.
    """
    path = resolve(name_or_path)
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except yaml.YAMLError as e:
        raise WorldError(path, '(file)', 'not valid YAML: %s' % str(e).replace('\n', ' '))
    if not isinstance(doc, dict):
        raise WorldError(path, '(file)', 'expected a mapping of keys, got %s' % type(doc).__name__)
    _check_keys(path, '', doc, TOP_KEYS, TOP_REQUIRED)
    name = doc['name']
    if not isinstance(name, str) or not name:
        raise WorldError(path, 'name', 'must be a non-empty string')
    bounds = doc['bounds']
    if not isinstance(bounds, dict):
        raise WorldError(path, 'bounds', 'must be a mapping with min and max')
    _check_keys(path, 'bounds.', bounds, {'min', 'max'}, {'min', 'max'})
    lo = _vector(path, 'bounds.min', bounds['min'])
    hi = _vector(path, 'bounds.max', bounds['max'])
    if np.any(hi <= lo):
        raise WorldError(path, 'bounds', 'max %s must exceed min %s on every axis' % (hi.tolist(), lo.tolist()))
    start = _vector(path, 'start', doc['start'])
    takeoff = _number(path, 'takeoff_height', doc.get('takeoff_height', 2.0), positive=True)
    room = doc.get('room')
    if room is not None:
        if not isinstance(room, dict):
            raise WorldError(path, 'room', 'must be a mapping with height and thickness')
        _check_keys(path, 'room.', room, ROOM_KEYS, ROOM_KEYS)
        room = {k: _number(path, 'room.' + k, room[k], positive=True) for k in ROOM_KEYS}
    raw_objects = doc.get('objects') or []
    if not isinstance(raw_objects, list):
        raise WorldError(path, 'objects', 'must be a list')
    objects = []
    for i, raw in enumerate(raw_objects):
        objects.append(_object(path, i, raw))
    names = [o['name'] for o in objects]
    for n in names:
        if names.count(n) > 1:
            raise WorldError(path, 'objects', 'the name %r is used twice' % n)
    cluttered = doc.get('cluttered')
    if cluttered is not None and not isinstance(cluttered, bool):
        raise WorldError(path, 'cluttered', 'must be true or false, got %r' % (cluttered,))
    world = World(path, name, lo, hi, start, takeoff, room, objects, cluttered)
    _check_placement(world)
    return world


def _check_keys(path, prefix, d, allowed, required):
    for k in d:
        if k not in allowed:
            raise WorldError(path, prefix + str(k), 'unknown key (allowed: %s)' % ', '.join(sorted(allowed)))
    for k in sorted(required):
        if k not in d:
            raise WorldError(path, prefix + k, 'missing')


def _number(path, key, value, positive=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise WorldError(path, key, 'must be a finite number, got %r' % (value,))
    if positive and value <= 0:
        raise WorldError(path, key, 'must be positive, got %r' % (value,))
    return float(value)


def _vector(path, key, value, n=3, positive=False):
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise WorldError(path, key, 'must be a list of %d numbers, got %r' % (n, value))
    return np.array([_number(path, '%s[%d]' % (key, i), v, positive) for i, v in enumerate(value)])


def _object(path, i, raw):
    where = 'objects[%d]' % i
    if not isinstance(raw, dict):
        raise WorldError(path, where, 'must be a mapping')
    _check_keys(path, where + '.', raw, OBJECT_KEYS, {'name', 'position'})
    where = 'objects[%d] (%s)' % (i, raw['name'])
    shapes = [s for s in SHAPES if s in raw]
    if len(shapes) != 1:
        raise WorldError(path, where, 'needs exactly one of %s, got %s' % (', '.join(SHAPES), shapes or 'none'))
    shape = shapes[0]
    obj = {'name': str(raw['name']), 'shape': shape, 'target': bool(raw.get('target', False)),
           'position': _vector(path, where + '.position', raw['position']),
           'rpy': _vector(path, where + '.rpy', raw.get('rpy', [0, 0, 0]))}
    if shape == 'mesh':
        if 'size' in raw and 'scale' in raw:
            raise WorldError(path, where, 'give size or scale, not both')
        obj['mesh_path'] = _mesh_path(path, where + '.mesh', raw['mesh'])
        try:
            vertices, faces = geometry.read_obj(obj['mesh_path'])
        except (OSError, ValueError) as e:
            raise WorldError(path, where + '.mesh', 'cannot load %s: %s' % (obj['mesh_path'], e))
        obj['mesh_scale'] = _mesh_scale(path, where, raw, vertices, obj['rpy'])
        obj['local_vertices'], obj['local_faces'] = vertices, faces
    else:
        params = raw[shape]
        if not isinstance(params, dict):
            raise WorldError(path, where + '.' + shape, 'must be a mapping of %s' % ', '.join(sorted(SHAPE_KEYS[shape])))
        _check_keys(path, where + '.' + shape + '.', params, SHAPE_KEYS[shape], SHAPE_KEYS[shape])
        if 'size' in raw or 'scale' in raw:
            raise WorldError(path, where, 'size/scale apply to meshes only; give the %s its own dimensions' % shape)
        if shape == 'box':
            obj['dims'] = {'size': _vector(path, where + '.box.size', params['size'], positive=True)}
        else:
            obj['dims'] = {k: _number(path, '%s.%s.%s' % (where, shape, k), v, positive=True)
                           for k, v in params.items()}
    return obj


def _mesh_path(path, key, mesh):
    if not isinstance(mesh, str) or not mesh:
        raise WorldError(path, key, 'must be a file name')
    local = os.path.join(os.path.dirname(path), mesh)
    if os.path.isfile(local):
        return local
    try:
        import pybullet_data  # only for its data path
        shipped = os.path.join(pybullet_data.getDataPath(), mesh)
    except ImportError:
        shipped = None
    if shipped and os.path.isfile(shipped):
        return shipped
    raise WorldError(path, key, '%r is neither a file next to the world nor a pybullet_data file' % mesh)


def _mesh_scale(path, where, raw, vertices, rpy):
    """Per-axis mesh scale (3,) in the mesh's own frame, from `size` (world frame) or `scale`."""
    if 'scale' in raw:
        s = raw['scale']
        if isinstance(s, (list, tuple)):
            return _vector(path, where + '.scale', s, positive=True)
        return np.full(3, _number(path, where + '.scale', s, positive=True))
    if 'size' not in raw:
        return np.ones(3)
    size = _vector(path, where + '.size', raw['size'], positive=True)
    # size is the extent along the object's own axes once stood up by roll and pitch, before its yaw:
    # length along its heading, width across it, height (for yaw 0, the world axes). A tilt that is
    # not a right angle has no such axes: refused.
    tilt = geometry.rpy_to_matrix([rpy[0], rpy[1], 0.0])
    perm = np.abs(tilt) > 0.999
    if not np.all(perm.sum(axis=0) == 1):
        raise WorldError(path, where + '.size', 'a size needs roll and pitch in multiples of pi/2 (the yaw may be '
                         'anything): with a tilted mesh, which extent it means is ambiguous; use scale')
    extent = vertices.max(axis=0) - vertices.min(axis=0)
    # upright axis w takes mesh axis m where perm[w, m]
    local_size = perm.T.astype(float) @ size
    return local_size / extent


def object_surface(obj):
    """The world-frame triangle mesh of one validated object, its footprint centred on
    `position` and its lowest point at position z.

    Returns:
        Surface.
    """
    shape = obj['shape']
    if shape == 'mesh':
        v, f = obj['local_vertices'] * obj['mesh_scale'], obj['local_faces']
    elif shape == 'box':
        v, f = geometry.box_mesh(obj['dims']['size'])
    elif shape == 'cylinder':
        v, f = geometry.cylinder_mesh(obj['dims']['radius'], obj['dims']['height'], CYLINDER_SEGMENTS)
    else:
        v, f = geometry.sphere_mesh(obj['dims']['radius'], SPHERE_SUBDIVISIONS)
    roll, pitch, yaw = obj['rpy']
    if shape == 'mesh' and yaw != 0.0:
        # a yawed mesh turns about the centre of its upright footprint, so `position` stays that
        # centre at any heading (the box of the turned mesh would move with the yaw)
        v = v @ geometry.rpy_to_matrix([roll, pitch, 0.0]).T
        lo, hi = v.min(axis=0), v.max(axis=0)
        v = (v - np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])) @ geometry.rpy_to_matrix([0, 0, yaw]).T
        return Surface(obj['name'], v + obj['position'], f, obj['target'], shape)
    v = v @ geometry.rpy_to_matrix(obj['rpy']).T
    lo, hi = v.min(axis=0), v.max(axis=0)
    offset = obj['position'] - np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
    return Surface(obj['name'], v + offset, f, obj['target'], shape)


def floor_surface(world):
    """Surface: the floor plane over the bounds' x-y extent at bounds z min."""
    lo, hi = world.bounds_min, world.bounds_max
    v = np.array([[lo[0], lo[1], lo[2]], [hi[0], lo[1], lo[2]], [hi[0], hi[1], lo[2]], [lo[0], hi[1], lo[2]]])
    return Surface('floor', v, [[0, 1, 2], [0, 2, 3]], False, 'floor')


def wall_surfaces(world):
    """list of Surface: the room's walls as boxes centred on the bounds' edges."""
    out = []
    for name, centre, size in world.walls():
        v, f = geometry.box_mesh(size)
        out.append(Surface(name, v + centre, f, False, 'wall'))
    return out


def _check_placement(world):
    lo, hi = world.bounds_min, world.bounds_max
    eps = 1e-6
    for i, obj in enumerate(world.objects):
        olo, ohi = object_surface(obj).aabb()
        if np.any(olo < lo - eps) or np.any(ohi > hi + eps):
            raise WorldError(world.path, 'objects[%d] (%s).position' % (i, obj['name']),
                             'the object spans %s..%s, outside the bounds %s..%s'
                             % (np.round(olo, 3).tolist(), np.round(ohi, 3).tolist(), lo.tolist(), hi.tolist()))
    s = world.start
    inner_lo, inner_hi = lo.copy(), hi.copy()
    if world.room:
        inner_lo[:2] += world.room['thickness'] / 2
        inner_hi[:2] -= world.room['thickness'] / 2
    if np.any(s[:2] - QUADROTOR_RADIUS < inner_lo[:2]) or np.any(s[:2] + QUADROTOR_RADIUS > inner_hi[:2]) \
            or s[2] < lo[2] or s[2] > hi[2]:
        raise WorldError(world.path, 'start', '%s leaves no room for the quadrotor inside the bounds/walls'
                         % s.tolist())
    if world.takeoff_height > hi[2] - lo[2]:
        raise WorldError(world.path, 'takeoff_height', '%.2f m is above the map volume' % world.takeoff_height)
    for i, obj in enumerate(world.objects):
        olo, ohi = object_surface(obj).aabb()
        if np.all(s[:2] > olo[:2] - QUADROTOR_RADIUS) and np.all(s[:2] < ohi[:2] + QUADROTOR_RADIUS) \
                and s[2] < ohi[2]:
            raise WorldError(world.path, 'start', '%s is inside (or within %.2f m of) objects[%d] (%s)'
                             % (s.tolist(), QUADROTOR_RADIUS, i, obj['name']))
