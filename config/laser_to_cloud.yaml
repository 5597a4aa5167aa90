# laser_to_cloud node. Loaded inside <node>.
frame_id: world
tf_timeout: 0.5              # [s] wall time to wait for a scan's transform before skipping it
