"""The `sim` component: the pybullet quadrotor with its LIDAR on an integer clock, from its parameters."""
from uav_explorer.core import lidar
from uav_explorer.core.params import Param, Spec, at_least, names, non_negative, positive, seconds_by_name
from uav_explorer.sim.simulator import Simulator

PARAMS = Spec('sim', [
    Param('world', str, 'a world name in config/worlds or a path to a world YAML'),
    Param('seed', int, 'seeds the range noise', non_negative),
    Param('gui', bool, "open pybullet's window"),
    Param('real_time_factor', float, '0 = as fast as the pipeline allows; 1 = wall-clock pace', non_negative),
    Param('duration', float, '[s] sim time after which the sim stops stepping (0 = never)', non_negative),
    Param('physics_rate', float, '[Hz] physics steps; the state and scan rates divide it', positive),
    Param('ray_threads', int, 'rayTestBatch threads (0: all cores); results do not depend on it', non_negative),
    Param('state_rate', float, '[Hz] ground_truth/state and /tf', positive),
    Param('sync_period', float, '[s] between lock-step sync points, a multiple of the scan and state periods',
          positive),
    Param('world_frame', str, 'the fixed frame'),
    Param('base_frame', str, "the quadrotor's body frame"),
    Param('laser_frame', str, "the LIDAR's frame"),
    Param('laser/rate', float, '[Hz] scans', positive),
    Param('laser/beams', int, 'beams per scan', at_least(2)),
    Param('laser/angle_min', float, '[rad] first beam'),
    Param('laser/angle_max', float, '[rad] last beam'),
    Param('laser/range_min', float, '[m] shorter ranges are invalid', non_negative),
    Param('laser/range_max', float, '[m] no return beyond', positive),
    Param('laser/noise_stddev', float, '[m] Gaussian range noise, seeded by ~seed', non_negative),
    Param('flight/max_xy', float, '[m/s] horizontal command limit', positive),
    Param('flight/max_z', float, '[m/s] vertical command limit', positive),
    Param('flight/max_yaw_rate', float, '[rad/s] yaw command limit', positive),
    Param('flight/max_accel', float, '[m/s^2]', positive),
    Param('flight/max_tilt', float, '[rad]', positive),
    Param('flight/velocity_gain', float, '[1/s] of the on-board velocity loop', positive),
    Param('flight/position_gain', float, '[1/s] hover hold after the command timeout', positive),
    Param('flight/attitude_frequency', float, '[rad/s] of the attitude loop', positive),
    Param('flight/timeout', float, '[s] without cmd_vel, then hover in place', positive),
    Param('wait_for', list, 'nodes whose acks on `processed` the sim waits for from the start', names),
    Param('register_consumers', bool, 'a node that acknowledges without being listed is waited for from then on'),
    Param('lag', dict, '[s] per node: how far a pure consumer (nothing it outputs feeds the flight) may fall '
          'behind', seconds_by_name),
])


def build(P, world):
    """The Simulator of these parameters, and how many physics steps lie between two sync points.

    Args:
        P (dict): PARAMS' values. world (uav_explorer.core.world.World).

    Returns:
        (Simulator, int).

    Raises:
        ValueError: rates that do not divide each other, a sync period that is not a multiple of the
            scan and state periods.
    """
    laser = {k: P['laser/' + k] for k in lidar.UTM30LX}
    flight = {k[len('flight/'):]: v for k, v in P.items() if k.startswith('flight/')}
    sim = Simulator(world, seed=P['seed'], physics_rate=P['physics_rate'], state_rate=P['state_rate'],
                    laser=laser, flight=flight, gui=P['gui'], ray_threads=P['ray_threads'])
    sync_every = int(round(P['sync_period'] * sim.physics_rate))
    if sync_every < 1 or sync_every % sim.scan_every or sync_every % sim.state_every:
        sim.close()
        raise ValueError('~sync_period must be a multiple of the scan and state periods')
    return sim, sync_every


def frames(P):
    """(world, base, laser) frame names."""
    return P['world_frame'], P['base_frame'], P['laser_frame']
