# An office: five rooms off a 2 m corridor, doors 1.6 m wide, about 20 x 12 x 3 m; a duck in
# three different rooms, one of them on a table. Strategies must go through doors to see them.
name: office
bounds: {min: [0, 0, 0], max: [20, 12, 3]}
start: [1.5, 6.0, 0]
cluttered: true              # obstacles: the cluttered-world settings (config/*_brake.yaml)
takeoff_height: 1.2
room: {height: 3.0, thickness: 0.15}
objects:
  - {name: corridor_north_0, box: {size: [2.62, 0.15, 3.00]}, position: [1.388, 7.000, 0]}
  - {name: corridor_north_1, box: {size: [5.40, 0.15, 3.00]}, position: [7.000, 7.000, 0]}
  - {name: corridor_north_2, box: {size: [4.90, 0.15, 3.00]}, position: [13.750, 7.000, 0]}
  - {name: corridor_north_3, box: {size: [2.12, 0.15, 3.00]}, position: [18.863, 7.000, 0]}
  - {name: corridor_south_0, box: {size: [4.12, 0.15, 3.00]}, position: [2.138, 5.000, 0]}
  - {name: corridor_south_1, box: {size: [8.40, 0.15, 3.00]}, position: [10.000, 5.000, 0]}
  - {name: corridor_south_2, box: {size: [4.12, 0.15, 3.00]}, position: [17.863, 5.000, 0]}
  - {name: room_n12_0, box: {size: [0.15, 4.85, 3.00]}, position: [7.000, 9.500, 0]}
  - {name: room_n23_0, box: {size: [0.15, 4.85, 3.00]}, position: [14.000, 9.500, 0]}
  - {name: room_s12_0, box: {size: [0.15, 4.85, 3.00]}, position: [10.000, 2.500, 0]}
  - {name: table, box: {size: [1.6, 1.0, 0.75]}, position: [15.5, 2.2, 0]}
  - {name: cabinet, box: {size: [0.6, 2.0, 1.8]}, position: [0.6, 2.5, 0]}
  - {name: desk, box: {size: [1.4, 0.8, 0.75]}, position: [10.5, 10.8, 0]}
  - {name: duck_north, mesh: duck.obj, rpy: [1.5708, 0, 0.6], size: [1.65, 1.15, 1.54], target: true, position: [3.0, 10.0, 0]}
  - {name: duck_east, mesh: duck.obj, rpy: [1.5708, 0, -1.2], size: [1.65, 1.15, 1.54], target: true, position: [17.5, 9.8, 0]}
  - {name: duck_on_table, mesh: duck.obj, rpy: [1.5708, 0, 3.0], size: [1.65, 1.15, 1.54], target: true, position: [15.5, 2.2, 0.75]}
