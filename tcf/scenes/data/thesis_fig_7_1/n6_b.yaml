# tcf scene 'thesis_fig_7_1_6b' (6 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_6b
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
  size: [0.1215, 0.0645, 0.078]
  position: [0.52975, 0.11133, 0.039]
  rpy: [0.0, 0.0, 0.51585]
  color: [0.92, 0.92, 0.92, 1.0]
  mass: 0.3886
  friction: 0.8
  material: diffuse
- name: obj1
  shape: cylinder
  size: [0.0535, 0.0535, 0.0605]
  position: [0.49491, 0.1721, 0.03025]
  rpy: [0.0, 0.0, 0.0]
  color: [0.05, 0.45, 0.42, 1.0]
  mass: 0.0892
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.0785, 0.042, 0.051]
  position: [0.44573, 0.03061, 0.0255]
  rpy: [0.0, 0.0, 0.35244]
  color: [0.08, 0.08, 0.08, 1.0]
  mass: 0.0899
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.121, 0.06, 0.085]
  position: [0.58804, -0.0414, 0.0425]
  rpy: [0.0, 0.0, -0.41771]
  color: [0.15, 0.3, 0.85, 1.0]
  mass: 0.3179
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.0675, 0.0505, 0.1]
  position: [0.55949, -0.10012, 0.05]
  rpy: [0.0, 0.0, -0.32205]
  color: [0.55, 0.25, 0.75, 1.0]
  mass: 0.1782
  friction: 0.8
  material: diffuse
- name: obj5
  shape: cylinder
  size: [0.034, 0.034, 0.045]
  position: [0.57198, -0.15327, 0.0225]
  rpy: [0.0, 0.0, 0.0]
  color: [0.95, 0.5, 0.1, 1.0]
  mass: 0.0248
  friction: 0.8
  material: diffuse
