# A world the planners were not tuned on: a 12 x 8 m hall with pillars, crates, a ball and a duck.
name: pillars_and_boxes
bounds: {min: [0, 0, 0], max: [12, 8, 4]}
start: [1.5, 1.5, 0]
cluttered: true              # obstacles: the cluttered-world settings (config/*_brake.yaml)
takeoff_height: 1.5
room: {height: 3.0, thickness: 0.15}
objects:
  - {name: pillar_1, cylinder: {radius: 0.3, height: 3.0}, position: [4, 4, 0]}
  - {name: pillar_2, cylinder: {radius: 0.3, height: 3.0}, position: [8, 4, 0]}
  - {name: crate_1, box: {size: [1.0, 1.0, 1.0]}, position: [6, 1.8, 0], rpy: [0, 0, 0.4]}
  - {name: crate_2, box: {size: [1.5, 0.8, 1.8]}, position: [10, 6, 0]}
  - {name: ball, sphere: {radius: 0.5}, position: [2.5, 6, 0]}
  - {name: duck, mesh: duck.obj, position: [6, 6, 0], rpy: [1.5708, 0, 0], size: [1.65, 1.15, 1.54], target: true}
