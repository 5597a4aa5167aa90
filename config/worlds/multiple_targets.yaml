# The paper's multiple-target room: three ducks.
name: multiple_targets
bounds: {min: [0, 0, 0], max: [10, 10, 5]}
start: [2, 2, 0]
cluttered: false             # the paper's law, as docs/reproduction was recorded
takeoff_height: 2.0
room: {height: 2.5, thickness: 0.15}
objects:
  - {name: duck_1, mesh: duck.obj, position: [5, 5, 0], rpy: [1.5708, 0, 0], size: [1.65, 1.15, 1.54], target: true}
  - {name: duck_2, mesh: duck.obj, position: [5, 8, 0], rpy: [1.5708, 0, 0], size: [1.65, 1.15, 1.54], target: true}
  - {name: duck_3, mesh: duck.obj, position: [8, 5, 0], rpy: [1.5708, 0, 0], size: [1.65, 1.15, 1.54], target: true}
