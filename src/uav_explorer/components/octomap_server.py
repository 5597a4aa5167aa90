"""The `octomap_server` component: an OctoMap built from clouds as octomap_server builds it, ROS-free.

Every cloud is inserted by ray casting from the sensor origin at the cloud's stamp: hits mark their
voxel occupied and the voxels on the way free; points with `ret` = 0 (beams that met nothing) and hits
beyond sensor_model/max_range clear free space only. Insertions of ``insert_batch`` consecutive scans
are merged exactly (uav_explorer.mapping.octomap_merge): the map equals inserting each scan on its own,
at a fraction of the cost; it is flushed before it is published or saved.
"""
import os

import numpy as np
import octomap

from uav_explorer.core import files, lidar
from uav_explorer.core.params import Param, Spec, between, non_negative, positive, probability, vector3
from uav_explorer.mapping import mapviz
from uav_explorer.mapping.octomap_merge import MergedInserter

PARAMS = Spec('octomap_server', [
    # octomap_server's
    Param('resolution', float, '[m] voxel edge', positive),
    Param('frame_id', str, 'the map frame'),
    Param('sensor_model/max_range', float, '[m] beams are inserted up to here (-1: whole beam)'),
    Param('sensor_model/hit', float, 'P(occupied) of a hit', probability),
    Param('sensor_model/miss', float, 'P(occupied) of a pass', probability),
    Param('sensor_model/min', float, 'clamping minimum', probability),
    Param('sensor_model/max', float, 'clamping maximum', probability),
    Param('occupancy_min_z', float, '[m] voxels shown and projected from here (hides the floor)'),
    Param('occupancy_max_z', float, '[m] ... up to here'),
    Param('latch', bool, 'latch the map topics'),
    Param('color_factor', float, 'hue range of the height colouring', positive),
    # ours
    Param('sensor_frame', str, 'the frame whose origin is the sensor'),
    Param('world', str, 'a world name or path whose bounds become the update box (mapping.launch sets it)',
          optional=True),
    Param('bbx_min', list, '[m] only voxels inside the box are updated (unset: the bounds of ~world, else '
          'unbounded)', vector3, optional=True),
    Param('bbx_max', list, '[m] the other corner of that box', vector3, optional=True),
    Param('clear_range', float, '[m] how far a beam without return clears when max_range is -1', positive),
    Param('publish_period', float, '[s] sim time between map publications, at its multiples (0: every scan)',
          non_negative),
    Param('marker_period', float, '[s] sim time between occupied_cells_vis_array publications (a multiple of '
          'publish_period), plus one when the map is saved', positive),
    Param('insert_batch', int, 'scans merged exactly per tree update (1: each scan on its own)', between(1, 255)),
    Param('tf_timeout', float, "[s] wall time to wait for a cloud's sensor transform", non_negative),
    Param('save_timeout', float, '[s] wall time ~save_map waits for the clouds it is asked for', positive),
    Param('lockstep', bool, 'acknowledge each cloud on `processed`'),
])


class OctomapMap:
    """The map of one trial and its publication schedule.

    Args:
        P (dict): PARAMS' values.
        world (World or None): its bounds are the update box when ``~bbx_min``/``~bbx_max`` are unset.

    Raises (from the constructor):
        ValueError: marker_period not a multiple of publish_period; only one of bbx_min and bbx_max.
    """

    def __init__(self, P, world=None):
        self.res = P['resolution']
        self.max_range = P['sensor_model/max_range']
        self.clear_range = P['clear_range']
        self.z_range = (P['occupancy_min_z'], P['occupancy_max_z'])
        self.publish_period = int(round(P['publish_period'] * 1e9))
        self.marker_period = int(round(P['marker_period'] * 1e9))
        if self.publish_period > 0 and self.marker_period % self.publish_period:
            raise ValueError('~marker_period: must be a multiple of ~publish_period (%g s), got %g s'
                             % (P['publish_period'], P['marker_period']))
        bbx = (P['bbx_min'], P['bbx_max'])
        if (bbx[0] is None) != (bbx[1] is None):
            raise ValueError('~bbx_min, ~bbx_max: set both or neither')
        if bbx[0] is None and world is not None:
            bbx = (world.bounds_min, world.bounds_max)
        self.bbx = None if bbx[0] is None else tuple(np.array(b, dtype=np.float64) for b in bbx)
        self.tree = octomap.OcTree(self.res)
        self.tree.setProbHit(P['sensor_model/hit'])
        self.tree.setProbMiss(P['sensor_model/miss'])
        self.tree.setClampingThresMin(P['sensor_model/min'])
        self.tree.setClampingThresMax(P['sensor_model/max'])
        self.batch = P['insert_batch']
        self.inserter = self._new_inserter()
        self.nonfinite_points = 0

    def _new_inserter(self):
        lo, hi = self.bbx if self.bbx is not None else (None, None)
        return MergedInserter(self.tree, batch=self.batch, max_range=self.max_range, lo=lo, hi=hi)

    def insert(self, origin, points, returned):
        """One cloud, from the sensor origin (3,) [m]; points (N, 3) in the map frame, returned (N,) bool.

        Returns:
            int: the non-finite points of this cloud (skipped).
        """
        reach = self.max_range if self.max_range > 0 else self.clear_range
        hits, ends, nonfinite = lidar.split_cloud(points, returned, origin, reach)
        self.nonfinite_points += nonfinite
        self.inserter.add_scan(origin, hits, ends)
        return nonfinite

    def publish_due(self, ns):
        """Whether the map is published after the cloud of stamp ns (at multiples of publish_period)."""
        return self.publish_period <= 0 or ns % self.publish_period == 0

    def markers_due(self, ns):
        return self.marker_period <= 0 or ns % self.marker_period == 0

    def occupied(self):
        """(N, 3) occupied voxel centres at the map resolution (after a flush)."""
        return self.inserter.occupied_centers()  # from the inserter's exact mirror: ms, not a leaf walk

    def shown(self, centers):
        """The voxels drawn and projected: those within occupancy_min_z .. occupancy_max_z."""
        zmin, zmax = self.z_range
        return centers[(centers[:, 2] >= zmin) & (centers[:, 2] <= zmax)]

    def projected(self, centers):
        """The 2-D occupancy grid of projected_map: (grid (h, w) int8, its lower corner (3,) [m])."""
        free = np.asarray(self.tree.extractPointCloud()[1]).reshape(-1, 3)
        if self.bbx is not None:
            lo, hi = self.bbx
        else:
            both = np.vstack([centers, free]) if len(free) else centers
            lo, hi = (both.min(axis=0), both.max(axis=0) + self.res) if len(both) else (np.zeros(3), np.ones(3))
        return mapviz.project(centers, free, lo, hi, self.res, *self.z_range), lo

    def binary(self):
        """The map as the bytes of a .bt file (flushed first). Raises ValueError if it cannot be encoded."""
        return self.inserter.binary()

    def save(self, path):
        """Writes the map as a .bt file: encoded in memory, written atomically, then read back and
        compared, so a full disk or a short write is a failure with the reason, never a map that looks
        saved.

        Returns:
            (bool, str): success, and the message (on failure: what was wrong; the map is kept).
        """
        asked, path = path, os.path.abspath(os.path.expanduser(path))
        folder = os.path.dirname(path)
        if not asked or not os.path.isdir(folder):
            return False, 'cannot save to %r: no such directory %s' % (asked, folder)
        try:
            data = self.binary()
        except ValueError as e:
            return False, 'cannot save %s: %s' % (path, e)
        try:
            files.write_atomic(path, data)
            with open(path, 'rb') as f:
                back = f.read()
            if back != data:
                raise OSError('read back %d bytes of the %d written' % (len(back), len(data)))
        except OSError as e:
            return False, '%scannot save %s (%d bytes): %s' % (files.disk_full(e), path, len(data), e)
        return True, 'saved %s' % path

    def message(self, binary):
        """The fields of an octomap_msgs/Octomap of the map as the last flush left it (the scans of the
        batch under way are not in yet, so asking for it never changes a trial): (id, resolution, data)
        with data the tree's stream without the file header, as octomap_msgs' binaryMapToMsg
        (writeBinaryData) and fullMapToMsg (writeData) make it.

        Raises:
            ValueError: the map cannot be encoded.
        """
        raw = self.inserter.binary(flush=False) if binary else self.inserter.full()
        head, sep, data = raw.partition(b'\ndata\n')
        if not sep:
            raise ValueError('the OctoMap library wrote no data section')
        return tree_id(head), self.res, data

    def leaves(self):
        return self.tree.getNumLeafNodes()

    def clear_box(self, lo, hi):
        """Sets every voxel in the box free; returns how many."""
        return self.inserter.clear_box(lo, hi)

    def reset(self):
        self.inserter.clear()


def tree_id(header):
    """The tree class an .bt/.ot file header names (its ``id`` line), 'OcTree' when it names none."""
    for line in header.split(b'\n'):
        if line.startswith(b'id '):
            return line[3:].strip().decode()
    return 'OcTree'
