# tcf scene 'thesis_fig_7_1_7b' (7 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_7b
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
  shape: cylinder
  size: [0.053, 0.053, 0.083]
  position: [0.552, -0.07324, 0.0415]
  rpy: [0.0, 0.0, 0.0]
  color: [0.05, 0.45, 0.42, 1.0]
  mass: 0.1197
  friction: 0.8
  material: diffuse
- name: obj1
  shape: cylinder
  size: [0.042, 0.042, 0.091]
  position: [0.50227, -0.02925, 0.0455]
  rpy: [0.0, 0.0, 0.0]
  color: [0.55, 0.25, 0.75, 1.0]
  mass: 0.0706
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.103, 0.0355, 0.1]
  position: [0.55685, -0.13646, 0.05]
  rpy: [0.0, 0.0, 0.06584]
  color: [0.1, 0.12, 0.4, 1.0]
  mass: 0.2027
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.0855, 0.0375, 0.039]
  position: [0.55663, -0.19265, 0.0195]
  rpy: [0.0, 0.0, -3.00247]
  color: [0.5, 0.5, 0.5, 1.0]
  mass: 0.0624
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.115, 0.042, 0.058]
  position: [0.58084, 0.07141, 0.029]
  rpy: [0.0, 0.0, -0.26453]
  color: [0.08, 0.08, 0.08, 1.0]
  mass: 0.1364
  friction: 0.8
  material: diffuse
- name: obj5
  shape: box
  size: [0.0755, 0.0345, 0.071]
  position: [0.56816, 0.01504, 0.0355]
  rpy: [0.0, 0.0, -0.30253]
  color: [0.85, 0.12, 0.12, 1.0]
  mass: 0.1293
  friction: 0.8
  material: diffuse
- name: obj6
  shape: box
  size: [0.097, 0.04, 0.0375]
  position: [0.46289, 0.11138, 0.01875]
  rpy: [0.0, 0.0, 3.11866]
  color: [0.95, 0.5, 0.1, 1.0]
  mass: 0.0722
  friction: 0.8
  material: diffuse
