# A held-out world (written before any strategy flew it, never used to tune anything): a car park,
# 24 x 16 x 4 m. Square columns every 6 m x 5 m, rows of parked cars, and a split-level deck 1.2 m
# high over its east end reached by a ramp; a duck between two cars, one on the deck, one at the
# foot of the deck's wall. Low cover everywhere: the cars hide what the scan plane passes over.
name: car_park
bounds: {min: [0, 0, 0], max: [24, 16, 4]}
start: [1.5, 8.0, 0]
cluttered: true              # obstacles: the cluttered-world settings (config/*_brake.yaml)
takeoff_height: 1.5
room: {height: 4.0, thickness: 0.15}
objects:
  - {name: column_1, box: {size: [0.50, 0.50, 4.00]}, position: [3.00, 3.00, 0]}
  - {name: column_2, box: {size: [0.50, 0.50, 4.00]}, position: [3.00, 8.00, 0]}
  - {name: column_3, box: {size: [0.50, 0.50, 4.00]}, position: [3.00, 13.00, 0]}
  - {name: column_4, box: {size: [0.50, 0.50, 4.00]}, position: [9.00, 3.00, 0]}
  - {name: column_5, box: {size: [0.50, 0.50, 4.00]}, position: [9.00, 8.00, 0]}
  - {name: column_6, box: {size: [0.50, 0.50, 4.00]}, position: [9.00, 13.00, 0]}
  - {name: column_7, box: {size: [0.50, 0.50, 4.00]}, position: [15.00, 3.00, 0]}
  - {name: column_8, box: {size: [0.50, 0.50, 4.00]}, position: [15.00, 8.00, 0]}
  - {name: column_9, box: {size: [0.50, 0.50, 4.00]}, position: [15.00, 13.00, 0]}
  - {name: car_1, box: {size: [1.80, 4.20, 1.45]}, position: [5.20, 2.40, 0]}
  - {name: car_2, box: {size: [1.80, 4.20, 1.45]}, position: [7.30, 2.40, 0]}
  - {name: car_3, box: {size: [1.80, 4.20, 1.45]}, position: [11.20, 2.40, 0]}
  - {name: car_4, box: {size: [1.80, 4.20, 1.45]}, position: [5.20, 13.60, 0]}
  - {name: car_5, box: {size: [1.80, 4.20, 1.45]}, position: [11.20, 13.60, 0]}
  - {name: car_6, box: {size: [1.80, 4.20, 1.45]}, position: [13.10, 13.60, 0]}
  - {name: car_7, box: {size: [4.20, 1.80, 1.45]}, position: [5.50, 6.20, 0]}
  - {name: car_8, box: {size: [4.20, 1.80, 1.45]}, position: [10.80, 6.20, 0]}
  - {name: car_9, box: {size: [4.20, 1.80, 1.45]}, position: [6.50, 9.80, 0]}
  - {name: car_10, box: {size: [4.20, 1.80, 1.45]}, position: [12.00, 9.80, 0]}
  - {name: deck, box: {size: [6.00, 15.70, 1.20]}, position: [20.92, 8.00, 0]}
  - {name: ramp, box: {size: [5.00, 3.00, 0.15]}, position: [15.45, 5.50, 0], rpy: [0, -0.2375, 0]}
  - {name: duck_cars, mesh: duck.obj, rpy: [1.5708, 0, 0.0], size: [1.65, 1.15, 1.54], target: true, position: [12.0, 8.0, 0]}
  - {name: duck_deck, mesh: duck.obj, rpy: [1.5708, 0, -0.5], size: [1.65, 1.15, 1.54], target: true, position: [21.0, 11.5, 1.2]}
  - {name: duck_wall, mesh: duck.obj, rpy: [1.5708, 0, 2.6], size: [1.65, 1.15, 1.54], target: true, position: [16.4, 10.8, 0]}
