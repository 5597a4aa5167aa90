# octomap_server node (octomap_server's parameter names). Its defaults: the node reads every key a launch file does not set from here.
resolution: 0.05             # [m]
frame_id: world
sensor_model:
  max_range: -1.0            # [m] -1: whole beam
  hit: 0.7
  miss: 0.4
  min: 0.12
  max: 0.97
occupancy_min_z: 0.1         # [m] hide the floor in markers and the projected map
occupancy_max_z: 5.0
latch: false
color_factor: 0.8            # hue range of the height colouring
# ours
sensor_frame: laser0_frame
clear_range: 10.0            # [m] beams without return clear this far when max_range is -1
publish_period: 1.0          # [s] sim time between map publications (every scan is inserted)
marker_period: 1.0           # [s] of occupied_cells_vis_array (a multiple of publish_period; mapping.launch's
                             # arg; experiment.launch sets 30 with record:=true: a full map every second is
                             # most of a bag), plus one when the map is saved
insert_batch: 40             # scans merged exactly per tree update (1 = each scan on its own)
tf_timeout: 5.0
save_timeout: 120.0          # [s] wall time ~save_map waits for the clouds up to its stamp
lockstep: true
