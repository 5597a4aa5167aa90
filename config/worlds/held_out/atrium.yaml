# A held-out world (written before any strategy flew it, never used to tune anything): a two-storey
# atrium, 16 x 12 x 6 m. A gallery 2.5 m deep runs round the walls at 3 m on columns, with a 1 m
# railing at its edge; a duck stands in the open middle, one on the ground floor under the gallery
# (hidden from above), and one up on the gallery. A planner must fly into both storeys.
name: atrium
bounds: {min: [0, 0, 0], max: [16, 12, 6]}
start: [8.0, 6.0, 0]
cluttered: true              # obstacles: the cluttered-world settings (config/*_brake.yaml)
takeoff_height: 1.5
room: {height: 6.0, thickness: 0.15}
objects:
  - {name: gallery_south, box: {size: [15.80, 2.50, 0.20]}, position: [8.00, 1.35, 3.00]}
  - {name: gallery_north, box: {size: [15.80, 2.50, 0.20]}, position: [8.00, 10.65, 3.00]}
  - {name: gallery_west, box: {size: [2.50, 6.80, 0.20]}, position: [1.35, 6.00, 3.00]}
  - {name: gallery_east, box: {size: [2.50, 6.80, 0.20]}, position: [14.65, 6.00, 3.00]}
  - {name: railing_south, box: {size: [10.80, 0.10, 1.00]}, position: [8.00, 2.55, 3.20]}
  - {name: railing_north, box: {size: [10.80, 0.10, 1.00]}, position: [8.00, 9.45, 3.20]}
  - {name: railing_west, box: {size: [0.10, 7.00, 1.00]}, position: [2.55, 6.00, 3.20]}
  - {name: railing_east, box: {size: [0.10, 7.00, 1.00]}, position: [13.45, 6.00, 3.20]}
  - {name: column_1, box: {size: [0.40, 0.40, 3.00]}, position: [2.60, 2.40, 0]}
  - {name: column_2, box: {size: [0.40, 0.40, 3.00]}, position: [2.60, 9.60, 0]}
  - {name: column_3, box: {size: [0.40, 0.40, 3.00]}, position: [6.00, 2.40, 0]}
  - {name: column_4, box: {size: [0.40, 0.40, 3.00]}, position: [6.00, 9.60, 0]}
  - {name: column_5, box: {size: [0.40, 0.40, 3.00]}, position: [10.00, 2.40, 0]}
  - {name: column_6, box: {size: [0.40, 0.40, 3.00]}, position: [10.00, 9.60, 0]}
  - {name: column_7, box: {size: [0.40, 0.40, 3.00]}, position: [13.40, 2.40, 0]}
  - {name: column_8, box: {size: [0.40, 0.40, 3.00]}, position: [13.40, 9.60, 0]}
  - {name: column_9, box: {size: [0.40, 0.40, 3.00]}, position: [2.40, 6.00, 0]}
  - {name: column_10, box: {size: [0.40, 0.40, 3.00]}, position: [13.60, 6.00, 0]}
  - {name: duck_open, mesh: duck.obj, rpy: [1.5708, 0, 0.8], size: [1.65, 1.15, 1.54], target: true, position: [10.5, 7.0, 0]}
  - {name: duck_under, mesh: duck.obj, rpy: [1.5708, 0, -2.0], size: [1.65, 1.15, 1.54], target: true, position: [13.2, 10.8, 0]}
  - {name: duck_gallery, mesh: duck.obj, rpy: [1.5708, 0, 1.9], size: [1.65, 1.15, 1.54], target: true, position: [3.5, 1.35, 3.20]}
