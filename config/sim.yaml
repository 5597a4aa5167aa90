# sim node (pybullet quadrotor + Hokuyo UTM-30LX, as hector_quadrotor). Its defaults, and the only ones:
# the node reads every key the parameter server lacks from here, and a unit test holds this file, the
# component's PARAMS and the generated parameter table together.
world: single_target         # sim.launch passes its args for world, seed, gui, real_time_factor, duration
seed: 0
gui: false
real_time_factor: 0.0        # 0: as fast as the pipeline allows; 1: wall-clock pace
duration: 0.0                # [s] sim time, then the sim stops stepping (0: never)
physics_rate: 200.0          # [Hz]
ray_threads: 1               # rayTestBatch threads (0: all cores); results do not depend on it. One:
                             # on 2 cores the other core maps, and threads only add hand-offs
state_rate: 100.0            # [Hz] ground_truth/state and /tf
sync_period: 0.05            # [s] lock-step sync points (a multiple of the scan and state periods)
world_frame: world
base_frame: base_link
laser_frame: laser0_frame
laser:
  rate: 40.0                 # [Hz]
  beams: 1081
  angle_min: -2.3562         # [rad]
  angle_max: 2.3562
  range_min: 0.2             # [m]
  range_max: 30.0
  noise_stddev: 0.004        # [m] Gaussian, seeded by ~seed
flight:
  max_xy: 2.0                # [m/s] horizontal command limit
  max_z: 1.0                 # [m/s]
  max_yaw_rate: 1.5          # [rad/s]
  max_accel: 4.0             # [m/s^2]
  max_tilt: 0.5              # [rad]
  velocity_gain: 4.0         # [1/s]
  position_gain: 1.5         # [1/s] hover hold after the timeout
  attitude_frequency: 25.0   # [rad/s]
  timeout: 0.5               # [s] without cmd_vel -> hover in place
wait_for: []                 # lock-step consumers from the start (experiment.launch lists them)
register_consumers: true     # a node that acknowledges unlisted is waited for from then on
# Slack for pure consumers (nothing they output feeds the flight): octomap_server's batched tree
# updates then run on the other core while the sim goes on, at most this far behind.
lag: {octomap_server: 2.0}   # [s]
