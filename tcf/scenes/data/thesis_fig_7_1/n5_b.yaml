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
  size: [0.1075, 0.052, 0.084]
  position: [0.57157, 0.14496, 0.042]
  rpy: [0.0, 0.0, -1.40397]
  color: [0.5, 0.5, 0.5, 1.0]
  mass: 0.1899
  friction: 0.8
  material: diffuse
- name: obj1
  shape: cylinder
  size: [0.039, 0.039, 0.0655]
  position: [0.62474, 0.15391, 0.03275]
  rpy: [0.0, 0.0, 0.0]
  color: [0.1, 0.75, 0.8, 1.0]
  mass: 0.0367
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.1105, 0.036, 0.05]
  position: [0.4787, 0.09701, 0.025]
  rpy: [0.0, 0.0, 2.91546]
  color: [0.92, 0.92, 0.92, 1.0]
  mass: 0.1362
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.0895, 0.0395, 0.05]
  position: [0.51223, -0.07705, 0.025]
  rpy: [0.0, 0.0, -1.25026]
  color: [0.08, 0.08, 0.08, 1.0]
  mass: 0.1198
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.118, 0.0565, 0.044]
  position: [0.45322, -0.0908, 0.022]
  rpy: [0.0, 0.0, -1.30876]
  color: [0.1, 0.12, 0.4, 1.0]
  mass: 0.1938
  friction: 0.8
  material: diffuse
