# tcf scene 'thesis_fig_7_1_5b' (5 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_5b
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
  size: [0.111, 0.0595, 0.084]
  position: [0.57157, 0.14496, 0.042]
  rpy: [0.0, 0.0, -1.40397]
  color: [0.5, 0.5, 0.5, 1.0]
  mass: 0.2244
  friction: 0.8
  material: diffuse
- name: obj1
  shape: cylinder
  size: [0.042, 0.042, 0.0655]
  position: [0.62191, 0.15344, 0.03275]
  rpy: [0.0, 0.0, 0.0]
  color: [0.1, 0.75, 0.8, 1.0]
  mass: 0.0425
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.111, 0.038, 0.05]
  position: [0.48467, 0.09696, 0.025]
  rpy: [0.0, 0.0, 2.91546]
  color: [0.92, 0.92, 0.92, 1.0]
  mass: 0.1444
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.091, 0.0425, 0.05]
  position: [0.51223, -0.07705, 0.025]
  rpy: [0.0, 0.0, -1.25026]
  color: [0.08, 0.08, 0.08, 1.0]
  mass: 0.131
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.121, 0.065, 0.044]
  position: [0.45582, -0.08972, 0.022]
  rpy: [0.0, 0.0, -1.30876]
  color: [0.1, 0.12, 0.4, 1.0]
  mass: 0.2287
  friction: 0.8
  material: diffuse
