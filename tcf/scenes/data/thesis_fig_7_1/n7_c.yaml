# tcf scene 'thesis_fig_7_1_7c' (7 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_7c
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
  size: [0.0445, 0.0445, 0.099]
  position: [0.61162, -0.01834, 0.0495]
  rpy: [0.0, 0.0, 0.0]
  color: [0.15, 0.3, 0.85, 1.0]
  mass: 0.0759
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.057, 0.0395, 0.0945]
  position: [0.56891, -0.04496, 0.04725]
  rpy: [0.0, 0.0, 2.09753]
  color: [0.95, 0.6, 0.7, 1.0]
  mass: 0.1266
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.0595, 0.0465, 0.036]
  position: [0.5189, -0.08818, 0.018]
  rpy: [0.0, 0.0, 1.43285]
  color: [0.1, 0.75, 0.8, 1.0]
  mass: 0.043
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.055, 0.036, 0.085]
  position: [0.62407, 0.12173, 0.0425]
  rpy: [0.0, 0.0, -0.01574]
  color: [0.08, 0.08, 0.08, 1.0]
  mass: 0.0697
  friction: 0.8
  material: diffuse
- name: obj4
  shape: cylinder
  size: [0.054, 0.054, 0.0745]
  position: [0.62294, 0.05745, 0.03725]
  rpy: [0.0, 0.0, 0.0]
  color: [0.85, 0.2, 0.6, 1.0]
  mass: 0.0866
  friction: 0.8
  material: diffuse
- name: obj5
  shape: box
  size: [0.146, 0.042, 0.052]
  position: [0.44551, 0.11919, 0.026]
  rpy: [0.0, 0.0, 1.25307]
  color: [0.92, 0.92, 0.92, 1.0]
  mass: 0.2035
  friction: 0.8
  material: diffuse
- name: obj6
  shape: box
  size: [0.123, 0.06, 0.055]
  position: [0.50621, 0.07908, 0.0275]
  rpy: [0.0, 0.0, 1.23139]
  color: [0.85, 0.12, 0.12, 1.0]
  mass: 0.2729
  friction: 0.8
  material: diffuse
