# tcf scene 'thesis_fig_7_1_6c' (6 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_6c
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
  size: [0.0615, 0.0425, 0.055]
  position: [0.62135, 0.00517, 0.0275]
  rpy: [0.0, 0.0, 0.24874]
  color: [0.15, 0.65, 0.2, 1.0]
  mass: 0.0891
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.1025, 0.05, 0.0705]
  position: [0.60002, 0.06654, 0.03525]
  rpy: [0.0, 0.0, 0.18275]
  color: [0.85, 0.2, 0.6, 1.0]
  mass: 0.2513
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.0835, 0.034, 0.098]
  position: [0.56771, 0.12569, 0.049]
  rpy: [0.0, 0.0, 0.31247]
  color: [0.92, 0.92, 0.92, 1.0]
  mass: 0.1723
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.093, 0.0395, 0.0485]
  position: [0.58337, -0.12174, 0.02425]
  rpy: [0.0, 0.0, -0.98159]
  color: [0.05, 0.45, 0.42, 1.0]
  mass: 0.0809
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.1245, 0.0565, 0.0665]
  position: [0.51627, -0.14095, 0.03325]
  rpy: [0.0, 0.0, -0.94177]
  color: [0.45, 0.05, 0.1, 1.0]
  mass: 0.2136
  friction: 0.8
  material: diffuse
- name: obj5
  shape: box
  size: [0.056, 0.0315, 0.051]
  position: [0.58749, -0.12763, 0.074]
  rpy: [0.0, 0.0, -0.76921]
  color: [0.95, 0.5, 0.1, 1.0]
  mass: 0.0411
  friction: 0.8
  material: diffuse
