# laser_to_cloud node. Its defaults: the node reads every key a launch file does not set from here.
frame_id: world
tf_timeout: 5.0              # [s] wall time to wait for a scan's transform before skipping it (generous:
                             # a skipped scan would make a trial depend on machine load)
lockstep: true               # acknowledge each scan on `processed` (replay.launch sets false)
