"""Ground-truth scoring of occupancy maps (docs/design.md, "Metrics"): surface completeness, target completeness
and surface accuracy of a map's occupied voxels against the world's own triangles.

ROS-free. The world's surfaces are the triangles the simulator builds its pybullet bodies from, so
they are exactly what the LIDAR hits.

Definitions (``tol`` defaults to 0.10 m; "within" means distance <= tol, plus 1 nm for rounding):

- ``surface_completeness``: fraction of ground-truth surface samples (about ``density`` per m²,
  uniform by area over every floor, wall and object triangle, kept where inside the map bounds)
  with an occupied voxel centre within tol.
- ``target_completeness``: the same over the samples of target objects only; ``None`` for a world
  without targets (undefined, and deliberately not NaN).
- ``surface_accuracy``: fraction of occupied voxel centres within tol of the true surface. The
  distance is the exact point-to-triangle distance, not the distance to the nearest sample: at
  400 samples/m² samples are ~5 cm apart, and the nearest sample overestimates the distance by up
  to a few cm, which would count a voxel 8 cm from a wall as inaccurate. Every voxel with a sample
  within tol is accurate for certain (the sample is on the surface); for the rest, a KD-tree over
  the centroids of the triangles subdivided to radius <= ``TRIANGLE_RADIUS`` gives a lower bound
  and candidate triangles for the exact test. An empty map scores 0.0 on all three.

Two code paths give the same numbers: a grid path for voxel centres on the OcTree grid of
``resolution`` (centres at (k + 0.5) * res, what :func:`occupied_centers` returns), with the
sample/voxel neighbourhoods precomputed once (~5-10 ms per score at 20k voxels), and a KD-tree
path for arbitrary points.
"""
import itertools
import logging
import threading

import numpy as np
import octomap
from scipy.spatial import cKDTree

LOG = logging.getLogger(__name__)

#: Subdivided triangles for the exact distance have every point within this of their centroid [m].
TRIANGLE_RADIUS = 0.05
#: Slack on "within tol" and on the bounds test, for floating-point rounding [m].
EPS = 1e-9
#: Octomap's key offset: voxel k spans [(k - 32768) * res, (k - 32767) * res).
KEY_OFFSET = 32768
_CHUNK = 4096


def triangle_areas(tris):
    """Args: tris (np.ndarray): (M, 3, 3) [m]. Returns: np.ndarray (M,) areas [m²]."""
    return 0.5 * np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1)


def sample_surfaces(world, density=400.0, seed=0):
    """Draws ground-truth surface samples uniformly by area.

    About ``density * area`` points are drawn over every triangle of every surface (triangle chosen
    with probability proportional to its area, then uniform barycentric coordinates); those outside
    the map bounds (inclusive, 1 nm slack) are dropped, so the density inside stays ``density``.

    Args:
        world (uav_explorer.core.world.World): the world.
        density (float): samples per m².
        seed (int): seed of the numpy Generator; the same seed gives the same samples.

    Returns:
        (points (N, 3) float64 [m], target (N,) bool, surface (N,) int32): ``surface`` indexes
        ``world.surfaces()`` (its ``.name``, ``.kind``).
    """
    surfaces = world.surfaces()
    tris = np.concatenate([s.triangles for s in surfaces])
    owner = np.repeat(np.arange(len(surfaces), dtype=np.int32), [len(s.faces) for s in surfaces])
    cum = np.cumsum(triangle_areas(tris))
    rng = np.random.default_rng(seed)
    n = int(round(density * cum[-1]))
    idx = np.minimum(np.searchsorted(cum, rng.random(n) * cum[-1], side='right'), len(tris) - 1)
    u, v = rng.random(n), rng.random(n)
    flip = u + v > 1.0
    u[flip], v[flip] = 1.0 - u[flip], 1.0 - v[flip]
    t = tris[idx]
    pts = t[:, 0] + u[:, None] * (t[:, 1] - t[:, 0]) + v[:, None] * (t[:, 2] - t[:, 0])
    inside = np.all((pts >= world.bounds_min - EPS) & (pts <= world.bounds_max + EPS), axis=1)
    surface = owner[idx[inside]]
    target = np.array([s.target for s in surfaces], dtype=bool)[surface]
    return pts[inside], target, surface


def subdivide(tris, radius):
    """Splits triangles at the midpoint of their longest edge until every point of each lies within
    ``radius`` of its centroid.

    Args:
        tris (np.ndarray): (M, 3, 3) [m].
        radius (float): [m].

    Returns:
        np.ndarray: (K, 3, 3) triangles covering the same surface.
    """
    done = []
    while len(tris):
        r = np.linalg.norm(tris - tris.mean(axis=1, keepdims=True), axis=2).max(axis=1)
        done.append(tris[r <= radius])
        big = tris[r > radius]
        k = np.argmax(np.linalg.norm(big[:, [1, 2, 0]] - big, axis=2), axis=1)
        rows = np.arange(len(big))
        a, b, c = big[rows, k], big[rows, (k + 1) % 3], big[rows, (k + 2) % 3]
        m = 0.5 * (a + b)
        tris = np.concatenate([np.stack([a, m, c], axis=1), np.stack([m, b, c], axis=1)])
    return np.concatenate(done)


def _segment_distance(p, a, b):
    ab = b - a
    t = np.clip(np.einsum('ij,ij->i', p - a, ab) / np.maximum(np.einsum('ij,ij->i', ab, ab), 1e-300), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=1)


def point_triangle_distance(points, tris):
    """Exact Euclidean distance of each point to its triangle.

    Args:
        points (np.ndarray): (K, 3) [m].
        tris (np.ndarray): (K, 3, 3) [m], one triangle per point (degenerate ones allowed).

    Returns:
        np.ndarray: (K,) distances [m].
    """
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    ab, ac, ap = b - a, c - a, points - a
    d00, d01, d11 = (np.einsum('ij,ij->i', x, y) for x, y in ((ab, ab), (ab, ac), (ac, ac)))
    d20, d21 = np.einsum('ij,ij->i', ap, ab), np.einsum('ij,ij->i', ap, ac)
    den = d00 * d11 - d01 * d01
    ok = den > 1e-24
    safe = np.where(ok, den, 1.0)
    v = (d11 * d20 - d01 * d21) / safe
    w = (d00 * d21 - d01 * d20) / safe
    inside = ok & (v >= 0) & (w >= 0) & (v + w <= 1)
    n = np.cross(ab, ac)
    plane = np.abs(np.einsum('ij,ij->i', ap, n)) / np.sqrt(np.where(ok, den, 1.0))
    edges = np.minimum(np.minimum(_segment_distance(points, a, b), _segment_distance(points, b, c)),
                       _segment_distance(points, c, a))
    return np.where(inside, plane, edges)


def voxel_keys(centers, resolution):
    """Voxel indices of points, octomap's grid without its 32768 offset.

    Args:
        centers (np.ndarray): (M, 3) [m].
        resolution (float): [m].

    Returns:
        np.ndarray: (M, 3) int64; the voxel k spans [k * res, (k + 1) * res).
    """
    return np.floor(np.asarray(centers, dtype=np.float64) / resolution).astype(np.int64)


def _linear(keys):
    k = keys + KEY_OFFSET  # 0..65535 on octomap's key range
    return (k[:, 0] << 32) | (k[:, 1] << 16) | k[:, 2]


def _unlinear(lin, resolution):
    k = np.stack([lin >> 32, (lin >> 16) & 0xFFFF, lin & 0xFFFF], axis=1) - KEY_OFFSET
    return (k + 0.5) * resolution


class Scorer:
    """Scores occupied voxel centres against one world's true surfaces (see the module docstring).

    Built once per world (1-2 s); :meth:`score` then takes ~7 ms for 20k voxels and 85k samples on
    the grid path, so it can run once per sim second during a trial.

    Args:
        world (uav_explorer.core.world.World): the world.
        density (float): ground-truth samples per m².
        seed (int): seed of the samples.
        tol (float): distance threshold [m].
        resolution (float or None): voxel size [m] of the maps to be scored, enabling the grid
            path; None scores everything on the KD-tree path. Points not on this grid fall back to
            the KD-tree path automatically.

    Attributes:
        samples (np.ndarray): (N, 3) surface samples [m].
        target (np.ndarray): (N,) bool, the sample lies on a target object.
        surface (np.ndarray): (N,) int32 index into ``surface_names``.
        surface_names (list of str): names of ``world.surfaces()``.
        sample_tree (scipy.spatial.cKDTree): of ``samples``.
    """

    def __init__(self, world, density=400.0, seed=0, tol=0.10, resolution=0.05):
        self.tol = float(tol)
        self._tol = self.tol + EPS
        self.samples, self.target, self.surface = sample_surfaces(world, density, seed)
        self.surface_names = [s.name for s in world.surfaces()]
        self.sample_tree = cKDTree(self.samples)
        self._tris = subdivide(np.concatenate([s.triangles for s in world.surfaces()]), TRIANGLE_RADIUS)
        self._rmax = float(np.linalg.norm(self._tris - self._tris.mean(axis=1, keepdims=True), axis=2).max())
        self._tri_tree = cKDTree(self._tris.mean(axis=1))
        self.resolution = None if resolution is None else float(resolution)
        if self.resolution is not None:
            self._build_grid()
        LOG.debug('scorer: %d samples (%d on targets), %d triangles for exact distances',
                  len(self.samples), int(self.target.sum()), len(self._tris))

    def _build_grid(self):
        """Precomputes, for every sample, the voxels whose centre lies within tol of it."""
        res, n = self.resolution, len(self.samples)
        span = int(np.ceil(self._tol / res)) + 1
        off = np.stack(np.meshgrid(*[np.arange(-span, span + 1)] * 3, indexing='ij'), -1).reshape(-1, 3)
        nearest = np.maximum(np.abs(off) - 0.5, 0.0) * res  # closest a sample in voxel 0 can get
        off = off[(nearest ** 2).sum(axis=1) <= self._tol ** 2]
        keys = voxel_keys(self.samples, res)
        perm = np.argsort(_linear(keys), kind='stable')  # neighbours' keys come out nearly sorted
        rows, lins = [], []
        for lo in range(0, n, _CHUNK):
            p = perm[lo:lo + _CHUNK]
            kk = keys[p, None, :] + off[None]
            d2 = (((kk + 0.5) * res - self.samples[p, None, :]) ** 2).sum(axis=2)
            s, o = np.nonzero(d2 <= self._tol ** 2)
            rows.append(p[s])
            lins.append(_linear(kk[s, o]))
        rows, lins = np.concatenate(rows), np.concatenate(lins)
        order = np.argsort(lins, kind='stable')
        lins = lins[order]
        first = np.r_[True, lins[1:] != lins[:-1]]
        self._near_keys = lins[first]  # every one of these voxels is near the surface
        # voxel j covers the samples _cover_rows[_cover_ptr[j]:_cover_ptr[j + 1]] (each pair once)
        self._cover_rows = rows[order].astype(np.int32)
        self._cover_ptr = np.r_[np.flatnonzero(first), len(lins)].astype(np.int64)
        # the last map scored: which near voxels it had, and per sample how many of them cover it,
        # so that the next map costs only the voxels that changed (maps change little in a second)
        self._occupied = np.zeros(len(self._near_keys), bool)
        self._count = np.zeros(n, np.int64)
        self._lock = threading.RLock()  # the monitor scores from two threads
        self._extra_keys = np.zeros(0, np.int64)  # voxels off _near_keys, with their exact verdict
        self._extra_ok = np.zeros(0, bool)

    def near_surface(self, points):
        """Whether each point lies within tol of a true surface (exact point-to-triangle distance).

        Args:
            points (np.ndarray): (K, 3) [m].

        Returns:
            np.ndarray: (K,) bool.
        """
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        d, _ = self.sample_tree.query(points, distance_upper_bound=2 * self._tol)
        ok = d <= self._tol
        rest = np.flatnonzero(~ok)
        if len(rest):
            dc, _ = self._tri_tree.query(points[rest], distance_upper_bound=2 * (self._tol + self._rmax))
            ok[rest[dc <= self._tol]] = True  # a centroid lies on the surface
            band = rest[(dc > self._tol) & (dc <= self._tol + self._rmax)]
            for lo in range(0, len(band), _CHUNK):
                idx = band[lo:lo + _CHUNK]
                ok[idx] = self._exact(points[idx])
        return ok

    def _exact(self, points):
        cand = self._tri_tree.query_ball_point(points, self._tol + self._rmax, return_sorted=False)
        counts = np.fromiter((len(c) for c in cand), np.int64, len(cand))
        tri = np.fromiter(itertools.chain.from_iterable(cand), np.int64, int(counts.sum()))
        owner = np.repeat(np.arange(len(points)), counts)
        within = point_triangle_distance(points[owner], self._tris[tri]) <= self._tol
        out = np.zeros(len(points), bool)
        out[owner[within]] = True
        return out

    def _on_grid(self, centers):
        g = centers / self.resolution - 0.5
        return np.all(np.abs(g - np.round(g)) < 1e-3)

    def score(self, occupied_centers):
        """Scores a map given the centres of its occupied voxels.

        Args:
            occupied_centers (np.ndarray): (M, 3) [m], finest-resolution voxel centres (expand
                pruned leaves first: :func:`occupied_centers` does).

        Returns:
            dict: ``surface_completeness``, ``surface_accuracy`` (floats in 0..1),
            ``target_completeness`` (float, or None without targets), ``occupied_voxels`` (int).
        """
        c = np.asarray(occupied_centers, dtype=np.float64).reshape(-1, 3)
        if len(c) == 0:
            covered, accurate = np.zeros(len(self.samples), bool), np.zeros(0, bool)
        elif self.resolution is not None and self._on_grid(c):
            covered, accurate = self._grid_score(c)
        else:
            d, _ = cKDTree(c).query(self.samples, distance_upper_bound=2 * self._tol)
            covered, accurate = d <= self._tol, self.near_surface(c)
        n_target = int(self.target.sum())
        return {
            'surface_completeness': float(covered.mean()) if len(covered) else 0.0,
            'target_completeness': float(covered[self.target].mean()) if n_target else None,
            'surface_accuracy': float(accurate.mean()) if len(accurate) else 0.0,
            'occupied_voxels': int(len(c)),
        }

    def covered(self, occupied_centers):
        """Which ground-truth samples have an occupied voxel centre within tol (the per-sample
        verdict behind the completeness metrics; no accuracy is computed).

        Args:
            occupied_centers (np.ndarray): (M, 3) [m], as for :meth:`score`.

        Returns:
            np.ndarray: (N,) bool over ``samples``.
        """
        c = np.asarray(occupied_centers, dtype=np.float64).reshape(-1, 3)
        if len(c) == 0:
            return np.zeros(len(self.samples), bool)
        if self.resolution is not None and self._on_grid(c):
            return self._grid_covered(c)[0]
        d, _ = cKDTree(c).query(self.samples, distance_upper_bound=2 * self._tol)
        return d <= self._tol

    def _grid_covered(self, centers):
        """(covered (N,) bool, lin, inv, near): the grid path's coverage and the voxel keys.

        A sample is covered when at least one occupied voxel near it is; the count of those is kept
        from the map before and updated by the near voxels that became occupied or free since, which
        gives the same integers as counting afresh (any map may follow any other)."""
        lin, inv = np.unique(_linear(voxel_keys(centers, self.resolution)), return_inverse=True)
        pos = np.minimum(np.searchsorted(self._near_keys, lin), len(self._near_keys) - 1)
        near = self._near_keys[pos] == lin
        occupied = np.zeros(len(self._near_keys), bool)
        occupied[pos[near]] = True
        with self._lock:
            changed = occupied != self._occupied
            n = len(self.samples)
            self._count += np.bincount(self._covered_by(np.flatnonzero(changed & occupied)), minlength=n)
            self._count -= np.bincount(self._covered_by(np.flatnonzero(changed & self._occupied)), minlength=n)
            self._occupied = occupied
            covered = self._count > 0
        return covered, lin, inv, near

    def _covered_by(self, cols):
        """The samples covered by near voxels `cols` (with repeats, one per voxel)."""
        starts = self._cover_ptr[cols]
        lens = self._cover_ptr[cols + 1] - starts
        total = int(lens.sum())
        if not total:
            return np.zeros(0, np.int32)
        skip = np.repeat(starts - (np.cumsum(lens) - lens), lens)  # each run's start minus where it lands
        return self._cover_rows[skip + np.arange(total)]

    def _grid_score(self, centers):
        with self._lock:  # _extra's memo is state too
            covered, lin, inv, near = self._grid_covered(centers)
            accurate = near.copy()
            accurate[~near] = self._extra(lin[~near])
        return covered, accurate[inv.ravel()]

    def _extra(self, lin):
        """Exact accuracy verdicts of voxels off the precomputed near set, memoised (geometry is fixed)."""
        if not len(lin):
            return np.zeros(0, bool)
        pos = np.minimum(np.searchsorted(self._extra_keys, lin), max(len(self._extra_keys) - 1, 0))
        known = (self._extra_keys[pos] == lin) if len(self._extra_keys) else np.zeros(len(lin), bool)
        out = np.zeros(len(lin), bool)
        out[known] = self._extra_ok[pos[known]]
        new = lin[~known]
        if len(new):
            ok = self.near_surface(_unlinear(new, self.resolution))
            out[~known] = ok
            keys = np.concatenate([self._extra_keys, new])
            order = np.argsort(keys, kind='stable')
            self._extra_keys, self._extra_ok = keys[order], np.concatenate([self._extra_ok, ok])[order]
        return out


def occupied_centers(tree):
    """Centres of the occupied voxels of an OcTree at its finest resolution.

    ``OcTree.extractPointCloud()`` does expand pruned leaves, but it also expands every free leaf
    (a pruned 1.6 m free leaf becomes 32768 points) with a numpy call per leaf: ~3 s on a room
    map. This walks the C++ leaf iterator once, reads only each leaf's value, and expands the
    occupied leaves that pruning merged (size > res) into their res-size voxels, vectorised by size.

    Args:
        tree (octomap.OcTree): the map (call ``updateInnerOccupancy()`` first if it was updated
            with lazy_eval; leaves are read as they are).

    Returns:
        np.ndarray: (M, 3) float64 voxel centres [m], ((k + 0.5) * res exactly, one per voxel).
    """
    res = tree.getResolution()
    thres = tree.getOccupancyThresLog()
    coords, sizes = [], []
    for it in tree.begin_leafs():
        if it.getValue() >= thres:  # isNodeOccupied
            coords.append(it.getCoordinate())
            sizes.append(it.getSize())
    if not coords:
        return np.zeros((0, 3))
    coords, n = np.array(coords), np.rint(np.array(sizes) / res).astype(np.int64)
    out = []
    for size in np.unique(n):
        c = coords[n == size]
        lo = np.rint(c / res - size / 2.0).astype(np.int64)  # first voxel index of each leaf
        if size == 1:
            out.append(lo)
            continue
        g = np.stack(np.meshgrid(*[np.arange(size)] * 3, indexing='ij'), -1).reshape(-1, 3)
        out.append((lo[:, None, :] + g[None]).reshape(-1, 3))
    return (np.concatenate(out) + 0.5) * res


def read_tree(path):
    """Reads an OctoMap file: .bt (binary) or .ot (full, with log-odds).

    Raises:
        FileNotFoundError: no such file.
        ValueError: the file is not a readable octree.
    """
    with open(path, 'rb') as f:
        head = f.read(64)
    p = path.encode() if isinstance(path, str) else bytes(path)
    if head.startswith(b'# Octomap OcTree binary file'):
        tree = octomap.OcTree(0.1)
        ok = tree.readBinary(p)
    elif head.startswith(b'# Octomap OcTree file'):
        tree = octomap.OcTree.read(p)
        ok = tree is not None
    else:
        ok = False
    if not ok:
        raise ValueError('%s: not an OctoMap .bt or .ot file' % path)
    return tree


def score_bt(path, world, scorer=None, **scorer_args):
    """Reads a map file and scores it.

    Args:
        path (str): a .bt (or .ot) file.
        world (World or str): the world, or its name/path for ``load_world``.
        scorer (Scorer or None): reuse a Scorer (building one takes 1-2 s).
        **scorer_args: density, seed, tol, resolution for a new Scorer.

    Returns:
        dict: as :meth:`Scorer.score`.
    """
    if scorer is None:
        if isinstance(world, str):
            from uav_explorer.core.world import load_world
            world = load_world(world)
        scorer = Scorer(world, **scorer_args)
    return scorer.score(occupied_centers(read_tree(path)))
