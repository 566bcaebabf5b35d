# tcf scene 'thesis_fig_7_1_3b' (3 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_3b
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
  size: [0.1495, 0.052, 0.03]
  position: [0.47432, 0.15704, 0.015]
  rpy: [0.0, 0.0, 0.16261]
  color: [0.85, 0.2, 0.6, 1.0]
  mass: 0.1515
  friction: 0.8
  material: diffuse
- name: obj1
  shape: cylinder
  size: [0.0595, 0.0595, 0.042]
  position: [0.49067, 0.08159, 0.021]
  rpy: [0.0, 0.0, 0.0]
  color: [0.95, 0.85, 0.15, 1.0]
  mass: 0.0677
  friction: 0.8
  material: diffuse
- name: obj2
  shape: cylinder
  size: [0.0345, 0.0345, 0.0425]
  position: [0.41258, 0.0886, 0.02125]
  rpy: [0.0, 0.0, 0.0]
  color: [0.5, 0.55, 0.1, 1.0]
  mass: 0.0177
  friction: 0.8
  material: diffuse
