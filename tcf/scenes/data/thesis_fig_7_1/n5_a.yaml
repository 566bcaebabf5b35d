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
  size: [0.103, 0.0455, 0.033]
  position: [0.50288, -0.15854, 0.0165]
  rpy: [0.0, 0.0, 1.51963]
  color: [0.5, 0.5, 0.5, 1.0]
  mass: 0.1018
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.0655, 0.0495, 0.0375]
  position: [0.44486, -0.16114, 0.01875]
  rpy: [0.0, 0.0, 1.55808]
  color: [0.85, 0.12, 0.12, 1.0]
  mass: 0.0499
  friction: 0.8
  material: diffuse
- name: obj2
  shape: cylinder
  size: [0.0435, 0.0435, 0.0705]
  position: [0.57128, -0.15842, 0.03525]
  rpy: [0.0, 0.0, 0.0]
  color: [0.95, 0.85, 0.15, 1.0]
  mass: 0.0518
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.063, 0.0325, 0.0455]
  position: [0.61756, -0.17408, 0.02275]
  rpy: [0.0, 0.0, -2.21043]
  color: [0.45, 0.05, 0.1, 1.0]
  mass: 0.0633
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.086, 0.059, 0.0545]
  position: [0.50335, -0.04877, 0.02725]
  rpy: [0.0, 0.0, 1.64018]
  color: [0.15, 0.65, 0.2, 1.0]
  mass: 0.1298
  friction: 0.8
  material: diffuse
