# controller node (the paper's P-controller, §III-E). Its defaults: the node reads every key a launch file does not set from here.
rate: 20.0                   # [Hz] control ticks on sim time (a divisor of the sync rate)
world: single_target         # planning.launch passes its arg: whether it is cluttered decides ~brake 'auto'
brake: auto                  # 'auto': the world file's `cluttered` says; true or false override it
v_max: 2.0                   # [m/s]
lookahead: 0.6               # [m] (0.05 with gain 1 is the paper's literal p[i+1]); short, so turns are not cut
gain: 1.6                    # [1/s] (cruise ~1.45 m/s)
step: 0.05                   # [m] path densification
goal_tolerance: 0.15         # [m]
yaw_mode: hold               # or travel
yaw_gain: 1.0
max_yaw_rate: 1.0
brake_speed: 0.0             # [m/s] a plan that turns the quadrotor round above this speed starts with a hover;
                             # 0: the paper's law, as docs/reproduction was recorded (controller_brake.yaml: 0.8)
brake_release: 0.2           # [m/s] ... which ends below this speed (controller.ReversalBrake)
brake_near: 0.3              # [m] ... and only near an Occupied Region of the plan's region_grid, measured
                             # from the way it stops (its velocity, |v|^2 / (2 brake_decel) long)
brake_sideways: 0.0          # [m] ... or that turns it so sharply that its motion across the new way would
                             # carry it more than this on (|v_perp|^2 / (2 brake_decel)); 0: reversals only
                             # (controller_brake.yaml: 0.1)
brake_decel: 2.0             # [m/s^2] about what the attitude loop reaches (controller.ReversalBrake)
lockstep: true               # acknowledge control ticks on `processed` for the sim's back-pressure
