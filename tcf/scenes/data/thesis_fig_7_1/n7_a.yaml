# tcf scene 'thesis_fig_7_1_7a' (7 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_7a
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
  size: [0.1195, 0.0565, 0.0825]
  position: [0.55521, -0.01506, 0.04125]
  rpy: [0.0, 0.0, 0.63039]
  color: [0.85, 0.12, 0.12, 1.0]
  mass: 0.2393
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.0855, 0.0315, 0.072]
  position: [0.58173, -0.07542, 0.036]
  rpy: [0.0, 0.0, 0.68252]
  color: [0.08, 0.08, 0.08, 1.0]
  mass: 0.1106
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.077, 0.0465, 0.0415]
  position: [0.60722, -0.14842, 0.02075]
  rpy: [0.0, 0.0, -2.87386]
  color: [0.55, 0.25, 0.75, 1.0]
  mass: 0.0952
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.1335, 0.047, 0.072]
  position: [0.55356, 0.06383, 0.036]
  rpy: [0.0, 0.0, 0.63241]
  color: [0.95, 0.6, 0.7, 1.0]
  mass: 0.2218
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.1025, 0.041, 0.071]
  position: [0.48744, 0.08807, 0.0355]
  rpy: [0.0, 0.0, 0.69411]
  color: [0.15, 0.3, 0.85, 1.0]
  mass: 0.1442
  friction: 0.8
  material: diffuse
- name: obj5
  shape: cylinder
  size: [0.0375, 0.0375, 0.0935]
  position: [0.54079, 0.13709, 0.04675]
  rpy: [0.0, 0.0, 0.0]
  color: [0.05, 0.45, 0.42, 1.0]
  mass: 0.0618
  friction: 0.8
  material: diffuse
- name: obj6
  shape: box
  size: [0.134, 0.05, 0.0915]
  position: [0.45101, 0.14721, 0.04575]
  rpy: [0.0, 0.0, 0.89199]
  color: [0.1, 0.12, 0.4, 1.0]
  mass: 0.2994
  friction: 0.8
  material: diffuse
