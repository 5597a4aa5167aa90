# controller node (the paper's P-controller, §III-E). Loaded inside <node>.
rate: 20.0                   # [Hz] control ticks on sim time (a divisor of the sync rate)
v_max: 2.0                   # [m/s]
lookahead: 0.6               # [m] (0.05 with gain 1 is the paper's literal p[i+1]); short, so turns are not cut
gain: 1.6                    # [1/s] (cruise ~1.45 m/s)
step: 0.05                   # [m] path densification
goal_tolerance: 0.15         # [m]
yaw_mode: hold               # or travel
yaw_gain: 1.0
max_yaw_rate: 1.0
lockstep: true               # acknowledge control ticks on `processed` for the sim's back-pressure
