# The paper's single-target room: a 10 x 10 m room, 2.5 m walls, one duck in the middle.
name: single_target
bounds: {min: [0, 0, 0], max: [10, 10, 5]}
start: [2, 2, 0]
cluttered: false             # the paper's law, as docs/reproduction was recorded
takeoff_height: 2.0
room: {height: 2.5, thickness: 0.15}
objects:
  - name: duck
    mesh: duck.obj            # pybullet_data's copy of the Sony COLLADA duck (Y-up)
    position: [5, 5, 0]
    rpy: [1.5708, 0, 0]
    size: [1.65, 1.15, 1.54]
    target: true
