# tcf scene 'thesis_fig_7_1_5c' (5 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_5c
generator: fixed
table:
  size: [0.8, 1.0]
  center: [0.65, 0.0]
  height: 0.0
  thickness: 0.05
  color: [0.55, 0.42, 0.3, 1.0]
  friction: 0.6
  material: diffuse
bin:
  center: [0.15, -0.55]
  size: [0.2, 0.3, 0.15]
  rim_height: 0.0
  wall: 0.01
  color: [0.2, 0.2, 0.25, 1.0]
objects:
- name: obj0
  shape: box
  size: [0.1235, 0.0555, 0.096]
  position: [0.4735, -0.14662, 0.048]
  rpy: [0.0, 0.0, -0.81736]
  color: [0.95, 0.6, 0.7, 1.0]
  mass: 0.459
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.102, 0.036, 0.0815]
  position: [0.50687, -0.08987, 0.04075]
  rpy: [0.0, 0.0, -0.79387]
  color: [0.1, 0.12, 0.4, 1.0]
  mass: 0.1668
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.09, 0.0475, 0.0995]
  position: [0.46637, 0.04465, 0.04975]
  rpy: [0.0, 0.0, -0.62951]
  color: [0.5, 0.55, 0.1, 1.0]
  mass: 0.1824
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.144, 0.0505, 0.0895]
  position: [0.5217, 0.09258, 0.04475]
  rpy: [0.0, 0.0, -0.68161]
  color: [0.5, 0.5, 0.5, 1.0]
  mass: 0.3456
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.0535, 0.051, 0.062]
  position: [0.52325, 0.09148, 0.1205]
  rpy: [0.0, 0.0, -0.59016]
  color: [0.95, 0.5, 0.1, 1.0]
  mass: 0.0707
  friction: 0.8
  material: diffuse
