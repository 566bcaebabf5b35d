# tcf scene 'thesis_fig_7_1_3a' (3 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_3a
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
  size: [0.1105, 0.0545, 0.068]
  position: [0.52046, 0.08282, 0.034]
  rpy: [0.0, 0.0, -1.07569]
  color: [0.5, 0.55, 0.1, 1.0]
  mass: 0.2352
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.0945, 0.0335, 0.088]
  position: [0.58557, 0.09464, 0.044]
  rpy: [0.0, 0.0, -1.08122]
  color: [0.05, 0.45, 0.42, 1.0]
  mass: 0.1533
  friction: 0.8
  material: diffuse
- name: obj2
  shape: cylinder
  size: [0.0395, 0.0395, 0.0595]
  position: [0.54211, -0.00182, 0.02975]
  rpy: [0.0, 0.0, 0.0]
  color: [0.95, 0.85, 0.15, 1.0]
  mass: 0.0449
  friction: 0.8
  material: diffuse
