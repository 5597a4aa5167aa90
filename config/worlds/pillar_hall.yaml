# A pillar hall: 16 x 16 x 4 m, a forest of pillars (0.3 m radius, 2 m apart) that occludes three
# ducks standing among them; every view of a duck is cut by pillars.
name: pillar_hall
bounds: {min: [0, 0, 0], max: [16, 16, 4]}
start: [1.2, 1.2, 0]
cluttered: true              # obstacles: the cluttered-world settings (config/*_brake.yaml)
takeoff_height: 1.5
room: {height: 4.0, thickness: 0.15}
objects:
  - {name: pillar_1, cylinder: {radius: 0.3, height: 4.0}, position: [3.0, 3.0, 0]}
  - {name: pillar_2, cylinder: {radius: 0.3, height: 4.0}, position: [3.0, 5.0, 0]}
  - {name: pillar_3, cylinder: {radius: 0.3, height: 4.0}, position: [3.0, 7.0, 0]}
  - {name: pillar_4, cylinder: {radius: 0.3, height: 4.0}, position: [3.0, 9.0, 0]}
  - {name: pillar_5, cylinder: {radius: 0.3, height: 4.0}, position: [3.0, 11.0, 0]}
  - {name: pillar_6, cylinder: {radius: 0.3, height: 4.0}, position: [3.0, 13.0, 0]}
  - {name: pillar_7, cylinder: {radius: 0.3, height: 4.0}, position: [5.0, 3.0, 0]}
  - {name: pillar_8, cylinder: {radius: 0.3, height: 4.0}, position: [5.0, 5.0, 0]}
  - {name: pillar_9, cylinder: {radius: 0.3, height: 4.0}, position: [5.0, 7.0, 0]}
  - {name: pillar_10, cylinder: {radius: 0.3, height: 4.0}, position: [5.0, 11.0, 0]}
  - {name: pillar_11, cylinder: {radius: 0.3, height: 4.0}, position: [5.0, 13.0, 0]}
  - {name: pillar_12, cylinder: {radius: 0.3, height: 4.0}, position: [7.0, 3.0, 0]}
  - {name: pillar_13, cylinder: {radius: 0.3, height: 4.0}, position: [7.0, 5.0, 0]}
  - {name: pillar_14, cylinder: {radius: 0.3, height: 4.0}, position: [7.0, 7.0, 0]}
  - {name: pillar_15, cylinder: {radius: 0.3, height: 4.0}, position: [7.0, 11.0, 0]}
  - {name: pillar_16, cylinder: {radius: 0.3, height: 4.0}, position: [7.0, 13.0, 0]}
  - {name: pillar_17, cylinder: {radius: 0.3, height: 4.0}, position: [9.0, 3.0, 0]}
  - {name: pillar_18, cylinder: {radius: 0.3, height: 4.0}, position: [9.0, 5.0, 0]}
  - {name: pillar_19, cylinder: {radius: 0.3, height: 4.0}, position: [9.0, 7.0, 0]}
  - {name: pillar_20, cylinder: {radius: 0.3, height: 4.0}, position: [9.0, 9.0, 0]}
  - {name: pillar_21, cylinder: {radius: 0.3, height: 4.0}, position: [9.0, 11.0, 0]}
  - {name: pillar_22, cylinder: {radius: 0.3, height: 4.0}, position: [9.0, 13.0, 0]}
  - {name: pillar_23, cylinder: {radius: 0.3, height: 4.0}, position: [11.0, 3.0, 0]}
  - {name: pillar_24, cylinder: {radius: 0.3, height: 4.0}, position: [11.0, 7.0, 0]}
  - {name: pillar_25, cylinder: {radius: 0.3, height: 4.0}, position: [11.0, 9.0, 0]}
  - {name: pillar_26, cylinder: {radius: 0.3, height: 4.0}, position: [13.0, 3.0, 0]}
  - {name: pillar_27, cylinder: {radius: 0.3, height: 4.0}, position: [13.0, 5.0, 0]}
  - {name: pillar_28, cylinder: {radius: 0.3, height: 4.0}, position: [13.0, 7.0, 0]}
  - {name: pillar_29, cylinder: {radius: 0.3, height: 4.0}, position: [13.0, 9.0, 0]}
  - {name: pillar_30, cylinder: {radius: 0.3, height: 4.0}, position: [13.0, 11.0, 0]}
  - {name: pillar_31, cylinder: {radius: 0.3, height: 4.0}, position: [13.0, 13.0, 0]}
  - {name: duck_1, mesh: duck.obj, rpy: [1.5708, 0, 0.4], size: [1.65, 1.15, 1.54], target: true, position: [6.0, 9.0, 0]}
  - {name: duck_2, mesh: duck.obj, rpy: [1.5708, 0, 2.2], size: [1.65, 1.15, 1.54], target: true, position: [11.0, 5.0, 0]}
  - {name: duck_3, mesh: duck.obj, rpy: [1.5708, 0, -0.9], size: [1.65, 1.15, 1.54], target: true, position: [11.0, 12.0, 0]}
