"""The reconstructed model of a trial and its scores as Tanks and Temples defines them. ROS-free.

The mesh: marching cubes (scikit-image) on the map's occupied voxels as an indicator volume (1 in an
occupied voxel, 0 elsewhere, level 0.5), so the surface runs half a voxel outside the occupied voxel
centres, round every mapped surface; written as PLY with trimesh. One mesh per target is the part
of it inside the target's box grown by ``CROP_MARGIN``.

The scores (Knapitsch et al. 2017, "Tanks and Temples"): points are sampled uniformly by area on the
reconstruction and on the true surfaces (``density`` per m², seeded); with d(p, S) the distance from
p to the nearest sample of S,

- precision(τ) = fraction of reconstruction samples with d(p, truth) <= τ,
- recall(τ)    = fraction of true-surface samples with d(q, reconstruction) <= τ,
- F(τ)         = 2 P R / (P + R) (0 when both are 0),
- chamfer      = mean d(p, truth) + mean d(q, reconstruction) [m] (the sum of the two means), over
  at most CHAMFER_SAMPLES points of each side drawn with a fixed seed (P and R use every point; their
  nearest-neighbour searches stop at the largest τ, which keeps a whole world's scores to seconds).

τ = 0.05 and 0.10 m. A world's scores use every true surface inside its bounds; a target's use its
own surfaces and its cropped mesh. An empty reconstruction scores 0 (and chamfer None).
"""
import io

import numpy as np
import trimesh
from scipy.spatial import cKDTree
from skimage import measure

from uav_explorer.evaluation import scoring
TAUS = (0.05, 0.10)
#: [m] a target's mesh is the reconstruction inside its box grown by this (the larger τ)
CROP_MARGIN = 0.10
#: samples per m² on both sides (about 3 cm apart, under the smaller τ)
DENSITY = 1000.0
#: points per side for the chamfer distance (its unbounded searches are what costs)
CHAMFER_SAMPLES = 20000


def mesh_from_voxels(centers, res):
    """The surface round occupied voxels.

    Args:
        centers (np.ndarray): (N, 3) occupied voxel centres [m], on the grid (k + 0.5) * res.
        res (float): voxel edge [m].

    Returns:
        trimesh.Trimesh: vertices [m] in the map frame (empty without voxels).
    """
    centers = np.asarray(centers, dtype=np.float64).reshape(-1, 3)
    if len(centers) == 0:
        return trimesh.Trimesh()
    keys = np.floor(centers / res).astype(np.int64)
    base = keys.min(axis=0) - 1  # one free voxel of padding on each side closes every surface
    shape = keys.max(axis=0) - base + 2
    volume = np.zeros(shape, dtype=np.float32)
    volume[tuple((keys - base).T)] = 1.0
    verts, faces, _, _ = measure.marching_cubes(volume, level=0.5, spacing=(res, res, res))
    verts += (base + 0.5) * res  # volume index i is the voxel whose centre is (base + i + 0.5) * res
    return trimesh.Trimesh(vertices=verts, faces=faces, process=False)


def crop(mesh, lo, hi, margin=CROP_MARGIN):
    """The faces of `mesh` whose three vertices lie inside [lo - margin, hi + margin] [m]."""
    if len(mesh.faces) == 0:
        return trimesh.Trimesh()
    lo, hi = np.asarray(lo, dtype=np.float64) - margin, np.asarray(hi, dtype=np.float64) + margin
    inside = np.all((mesh.vertices >= lo) & (mesh.vertices <= hi), axis=1)
    keep = inside[mesh.faces].all(axis=1)
    if not keep.any():
        return trimesh.Trimesh()
    return mesh.submesh([np.flatnonzero(keep)], append=True)


def sample(mesh, density=DENSITY, seed=0):
    """(K, 3) points uniform by area on the mesh, about density per m² (seeded; none when empty)."""
    if len(mesh.faces) == 0 or mesh.area <= 0:
        return np.zeros((0, 3))
    count = max(1, int(round(mesh.area * density)))
    points, _ = trimesh.sample.sample_surface(mesh, count, seed=seed)
    return np.asarray(points, dtype=np.float64)


def scores(recon_points, truth_points, taus=TAUS, chamfer=True, truth_tree=None):
    """Precision, recall and F at each τ, and the chamfer distance, between two point samples.

    Args:
        chamfer (bool): also the chamfer distance, whose unbounded searches are half the cost; the
            monitor's scores every 5 s leave it out (coverage.csv has no chamfer column).
        truth_tree (scipy.spatial.cKDTree): the tree of `truth_points`, when the caller keeps one
            (:meth:`Truth.tree`); the results are the same with a tree built here.

    Returns:
        dict: ``precision_5cm``, ``recall_5cm``, ``fscore_5cm`` (and ``_10cm``; keys named by τ in
        cm), ``chamfer_m`` (None when either side is empty; absent with ``chamfer=False``).
    """
    out = {}
    if len(recon_points) == 0 or len(truth_points) == 0:
        for tau in taus:
            out.update({'precision_%s' % _cm(tau): 0.0, 'recall_%s' % _cm(tau): 0.0, 'fscore_%s' % _cm(tau): 0.0})
        if chamfer:
            out['chamfer_m'] = None
        return out
    truth_tree = cKDTree(truth_points) if truth_tree is None else truth_tree
    recon_tree = cKDTree(recon_points)
    bound = max(taus) + 2 * scoring.EPS  # farther is inf: only "within tau" matters here
    d_rt = truth_tree.query(recon_points, distance_upper_bound=bound)[0]
    d_tr = recon_tree.query(truth_points, distance_upper_bound=bound)[0]
    for tau in taus:
        p = float(np.mean(d_rt <= tau + scoring.EPS))
        r = float(np.mean(d_tr <= tau + scoring.EPS))
        out.update({'precision_%s' % _cm(tau): p, 'recall_%s' % _cm(tau): r,
                    'fscore_%s' % _cm(tau): 2 * p * r / (p + r) if p + r > 0 else 0.0})
    if not chamfer:
        return out
    rng = np.random.default_rng(0)
    sub_r = recon_points[rng.permutation(len(recon_points))[:CHAMFER_SAMPLES]]
    sub_t = truth_points[rng.permutation(len(truth_points))[:CHAMFER_SAMPLES]]
    out['chamfer_m'] = float(truth_tree.query(sub_r)[0].mean() + recon_tree.query(sub_t)[0].mean())
    return out


def _cm(tau):
    return '%dcm' % int(round(tau * 100))


class Truth:
    """The world's true surfaces, sampled once: all of them and each target's.

    Args:
        world (uav_explorer.core.world.World). density (float): per m². seed (int).

    Attributes:
        points (np.ndarray): (N, 3) samples inside the bounds. targets (dict): name -> (lo, hi, (M, 3)).
    """

    def __init__(self, world, density=DENSITY, seed=0):
        self.density = float(density)
        self.points, _, owner = scoring.sample_surfaces(world, density, seed)
        surfaces = world.surfaces()
        self.targets = {}
        for i, s in enumerate(surfaces):
            if s.target:
                lo, hi = s.aabb()
                self.targets[s.name] = (lo, hi, self.points[owner == i])
        # built here, once: the samples never change, the monitor scores every target every 5 s, and
        # its map callback and finish() may ask at the same time (a lazy build could run twice)
        self._trees = {name: cKDTree(pts) for name, (_lo, _hi, pts) in self.targets.items()}

    def tree(self, name):
        """The k-d tree of target `name`'s samples."""
        return self._trees[name]


def score_targets(centers, res, truth, seed=0, chamfer=True):
    """Per target, the scores of the mesh of the voxels near it (cheap: only its box is meshed).

    Args:
        chamfer (bool): with the chamfer distance (see :func:`scores`).

    Returns:
        dict: target name -> scores (see :func:`scores`).
    """
    centers = np.asarray(centers, dtype=np.float64).reshape(-1, 3)
    out = {}
    for name, (lo, hi, pts) in truth.targets.items():
        near = np.all((centers >= lo - CROP_MARGIN - res) & (centers <= hi + CROP_MARGIN + res), axis=1)
        mesh = crop(mesh_from_voxels(centers[near], res), lo, hi)
        out[name] = scores(sample(mesh, truth.density, seed), pts, chamfer=chamfer, truth_tree=truth.tree(name))
    return out


def mean_over_targets(per_target):
    """The mean of each score over the targets (chamfer over those that have one; None if none)."""
    if not per_target:
        return {}
    keys = next(iter(per_target.values())).keys()
    out = {}
    for k in keys:
        vals = [v[k] for v in per_target.values() if v[k] is not None]
        out[k] = float(np.mean(vals)) if vals else None
    return out


def ply_bytes(mesh):
    """The mesh as a binary PLY file's bytes (written atomically by the caller)."""
    buf = io.BytesIO()
    mesh.export(buf, file_type='ply')
    return buf.getvalue()
