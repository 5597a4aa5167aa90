# A warehouse: two blocks of shelf rows 1 m deep and 3 m high with 3 m aisles, about 25 x 20 x 5 m;
# ducks at three heights: on the floor of an aisle, on a pallet, and on top of a shelf.
name: warehouse
bounds: {min: [0, 0, 0], max: [25, 20, 5]}
start: [1.5, 1.5, 0]
cluttered: true              # obstacles: the cluttered-world settings (config/*_brake.yaml)
takeoff_height: 1.5
room: {height: 5.0, thickness: 0.15}
objects:
  - {name: shelf_0_0, box: {size: [7.0, 1.0, 3.0]}, position: [7.5, 4.0, 0]}
  - {name: shelf_0_1, box: {size: [7.0, 1.0, 3.0]}, position: [17.5, 4.0, 0]}
  - {name: shelf_1_0, box: {size: [7.0, 1.0, 3.0]}, position: [7.5, 8.0, 0]}
  - {name: shelf_1_1, box: {size: [7.0, 1.0, 3.0]}, position: [17.5, 8.0, 0]}
  - {name: shelf_2_0, box: {size: [7.0, 1.0, 3.0]}, position: [7.5, 12.0, 0]}
  - {name: shelf_2_1, box: {size: [7.0, 1.0, 3.0]}, position: [17.5, 12.0, 0]}
  - {name: shelf_3_0, box: {size: [7.0, 1.0, 3.0]}, position: [7.5, 16.0, 0]}
  - {name: shelf_3_1, box: {size: [7.0, 1.0, 3.0]}, position: [17.5, 16.0, 0]}
  - {name: pallet, box: {size: [1.2, 1.0, 1.0]}, position: [23.0, 10.0, 0]}
  - {name: crates, box: {size: [1.5, 1.5, 2.0]}, position: [2.0, 17.5, 0]}
  - {name: duck_aisle, mesh: duck.obj, rpy: [1.5708, 0, 1.57], size: [1.65, 1.15, 1.54], target: true, position: [8.0, 10.0, 0]}
  - {name: duck_pallet, mesh: duck.obj, rpy: [1.5708, 0, 0.3], size: [1.65, 1.15, 1.54], target: true, position: [23.0, 10.0, 1.0]}
  - {name: duck_shelf, mesh: duck.obj, rpy: [1.5708, 0, 0], size: [1.65, 1.15, 1.54], target: true, position: [17.5, 16.0, 3.0]}
