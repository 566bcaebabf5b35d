# tcf scene 'thesis_fig_7_1_6a' (6 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_6a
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
  size: [0.064, 0.0415, 0.093]
  position: [0.42756, 0.04298, 0.0465]
  rpy: [0.0, 0.0, 0.12361]
  color: [0.1, 0.75, 0.8, 1.0]
  mass: 0.1492
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.078, 0.042, 0.0825]
  position: [0.42294, 0.10482, 0.04125]
  rpy: [0.0, 0.0, 0.15609]
  color: [0.45, 0.05, 0.1, 1.0]
  mass: 0.1437
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.0965, 0.055, 0.039]
  position: [0.45457, -0.02805, 0.0195]
  rpy: [0.0, 0.0, 0.10633]
  color: [0.92, 0.92, 0.92, 1.0]
  mass: 0.1158
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.073, 0.033, 0.073]
  position: [0.48649, -0.11389, 0.0365]
  rpy: [0.0, 0.0, -0.67642]
  color: [0.95, 0.6, 0.7, 1.0]
  mass: 0.1199
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.119, 0.044, 0.0815]
  position: [0.58655, -0.00455, 0.04075]
  rpy: [0.0, 0.0, 0.27304]
  color: [0.95, 0.5, 0.1, 1.0]
  mass: 0.2653
  friction: 0.8
  material: diffuse
- name: obj5
  shape: box
  size: [0.142, 0.03, 0.0425]
  position: [0.57636, -0.12695, 0.02125]
  rpy: [0.0, 0.0, 1.9165]
  color: [0.85, 0.2, 0.6, 1.0]
  mass: 0.0767
  friction: 0.8
  material: diffuse
