# tcf scene 'thesis_fig_7_1_3c' (3 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_3c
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
  size: [0.068, 0.06, 0.038]
  position: [0.58741, 0.10397, 0.019]
  rpy: [0.0, 0.0, 0.8822]
  color: [0.95, 0.85, 0.15, 1.0]
  mass: 0.094
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.1305, 0.036, 0.054]
  position: [0.54047, 0.14782, 0.027]
  rpy: [0.0, 0.0, 0.91297]
  color: [0.5, 0.5, 0.5, 1.0]
  mass: 0.11
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.1195, 0.0465, 0.084]
  position: [0.45516, 0.03897, 0.042]
  rpy: [0.0, 0.0, 0.86802]
  color: [0.1, 0.12, 0.4, 1.0]
  mass: 0.3061
  friction: 0.8
  material: diffuse
