"""The pybullet world: static bodies from a World's surfaces, the quadrotor, contacts, ray casts.

ROS-free; the only module (with its siblings in sim/) that imports pybullet.
"""
import logging

import numpy as np
import pybullet

from uav_explorer.core import resources
LOG = logging.getLogger(__name__)

#: base_link height above the floor when resting on the legs [m]
LEG_HEIGHT = 0.2
#: collision groups: the world's bodies hit rays; the quadrotor does not see itself
WORLD_GROUP, QUAD_GROUP = 1, 2
#: rayTestBatch's limit per call
MAX_RAYS = 16383


class PhysicsWorld:
    """A pybullet client holding one world and one quadrotor.

    Args:
        world (uav_explorer.core.world.World): the validated world.
        rate (float): physics rate [Hz].
        gui (bool): open pybullet's window instead of DIRECT mode.
    """

    def __init__(self, world, rate=200.0, gui=False):
        self.client = pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT)
        self.p = _Client(self.client)
        self.p.resetSimulation()
        self.p.setGravity(0, 0, -9.81)
        self.p.setTimeStep(1.0 / rate)
        # Deterministic solver settings: same inputs, same trajectory.
        self.p.setPhysicsEngineParameter(deterministicOverlappingPairs=1, numSolverIterations=50)
        self.names = {}
        for surface in world.surfaces():
            body = self._static_mesh(surface)
            self.names[body] = surface.name
        start = world.start + np.array([0.0, 0.0, LEG_HEIGHT])
        self.quad = self.p.loadURDF(resources.path('urdf', 'quadrotor.urdf'), start.tolist(), [0, 0, 0, 1],
                                    flags=pybullet.URDF_USE_INERTIA_FROM_FILE)
        self.p.changeDynamics(self.quad, -1, linearDamping=0.0, angularDamping=0.0)
        self.p.setCollisionFilterGroupMask(self.quad, -1, QUAD_GROUP, WORLD_GROUP)
        self.mass = self.p.getDynamicsInfo(self.quad, -1)[0]
        self.inertia = np.array(self.p.getDynamicsInfo(self.quad, -1)[2])
        self.floor = [b for b, n in self.names.items() if n == 'floor'][0]
        if gui:
            centre = ((world.bounds_min + world.bounds_max) / 2).tolist()
            size = float(np.max(world.bounds_max - world.bounds_min))
            self.p.resetDebugVisualizerCamera(0.9 * size, 45, -35, [centre[0], centre[1], 0.5])

    def _static_mesh(self, surface):
        # Every static body is the exact triangle mesh the scorer samples.
        flags = pybullet.GEOM_FORCE_CONCAVE_TRIMESH
        shape = self.p.createCollisionShape(pybullet.GEOM_MESH, vertices=surface.vertices.tolist(),
                                            indices=surface.faces.ravel().tolist(), flags=flags)
        visual = -1
        if self.p.getConnectionInfo()['connectionMethod'] == pybullet.GUI:
            color = [0.9, 0.8, 0.1, 1] if surface.target else [0.7, 0.7, 0.7, 1]
            visual = self.p.createVisualShape(pybullet.GEOM_MESH, vertices=surface.vertices.tolist(),
                                              indices=surface.faces.ravel().tolist(), rgbaColor=color)
        body = self.p.createMultiBody(0, shape, visual, [0, 0, 0], [0, 0, 0, 1])
        self.p.setCollisionFilterGroupMask(body, -1, WORLD_GROUP, WORLD_GROUP | QUAD_GROUP)
        return body

    def state(self):
        """Returns: (position (3,), quaternion xyzw (4,), linear velocity (3,), angular velocity (3,)),
        world frame, SI units."""
        pos, quat = self.p.getBasePositionAndOrientation(self.quad)
        lin, ang = self.p.getBaseVelocity(self.quad)
        return np.array(pos), np.array(quat), np.array(lin), np.array(ang)

    def apply(self, force, torque):
        """Applies a world-frame force [N] at the centre of mass and a world-frame torque [N m] for
        the next step."""
        pos = self.p.getBasePositionAndOrientation(self.quad)[0]
        self.p.applyExternalForce(self.quad, -1, list(force), pos, pybullet.WORLD_FRAME)
        self.p.applyExternalTorque(self.quad, -1, list(torque), pybullet.WORLD_FRAME)

    def step(self):
        self.p.stepSimulation()

    def contacts(self):
        """Returns: list of (other body name, contact point on the quadrotor (3,))."""
        return [(self.names.get(c[2], str(c[2])), np.array(c[5]))
                for c in self.p.getContactPoints(bodyA=self.quad)]

    def cast(self, origins, ends, threads=0):
        """Casts rays against the world (never the quadrotor).

        Args:
            origins (np.ndarray): (N, 3) ray starts [m].
            ends (np.ndarray): (N, 3) ray ends [m].
            threads (int): rayTestBatch's numThreads (0: all cores). Rays are independent, so the
                result does not depend on it; in lock-step the other core is mostly idle while the
                sim casts.

        Returns:
            np.ndarray: (N,) hit fraction along each ray in [0, 1], or inf where nothing was hit.
        """
        out = np.full(len(origins), np.inf)
        for a in range(0, len(origins), MAX_RAYS):
            # ndarrays go in directly (~0.4 ms faster per scan than lists)
            res = self.p.rayTestBatch(np.ascontiguousarray(origins[a:a + MAX_RAYS]),
                                      np.ascontiguousarray(ends[a:a + MAX_RAYS]),
                                      numThreads=threads, collisionFilterMask=WORLD_GROUP)
            out[a:a + len(res)] = np.fromiter((r[2] if r[0] >= 0 else np.inf for r in res), float, len(res))
        return out

    def close(self):
        if self.p.isConnected():
            self.p.disconnect()


class _Client:
    """Binds a pybullet client id to every call, so several worlds can live in one process."""

    def __init__(self, client):
        self._client = client

    def __getattr__(self, name):
        fn = getattr(pybullet, name)

        def bound(*args, **kwargs):
            return fn(*args, physicsClientId=self._client, **kwargs)
        return bound
