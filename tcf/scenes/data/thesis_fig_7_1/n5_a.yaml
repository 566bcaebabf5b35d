# tcf scene 'thesis_fig_7_1_5a' (5 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_5a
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
  size: [0.1055, 0.0505, 0.033]
  position: [0.50288, -0.15854, 0.0165]
  rpy: [0.0, 0.0, 1.51963]
  color: [0.5, 0.5, 0.5, 1.0]
  mass: 0.1157
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.071, 0.056, 0.0375]
  position: [0.44722, -0.16324, 0.01875]
  rpy: [0.0, 0.0, 1.55808]
  color: [0.85, 0.12, 0.12, 1.0]
  mass: 0.0612
  friction: 0.8
  material: diffuse
- name: obj2
  shape: cylinder
  size: [0.048, 0.048, 0.0705]
  position: [0.5634, -0.15793, 0.03525]
  rpy: [0.0, 0.0, 0.0]
  color: [0.95, 0.85, 0.15, 1.0]
  mass: 0.0631
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.0635, 0.0335, 0.0455]
  position: [0.60431, -0.17177, 0.02275]
  rpy: [0.0, 0.0, -2.21043]
  color: [0.45, 0.05, 0.1, 1.0]
  mass: 0.0657
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.093, 0.069, 0.0545]
  position: [0.50256, -0.05314, 0.02725]
  rpy: [0.0, 0.0, 1.64018]
  color: [0.15, 0.65, 0.2, 1.0]
  mass: 0.1642
  friction: 0.8
  material: diffuse
