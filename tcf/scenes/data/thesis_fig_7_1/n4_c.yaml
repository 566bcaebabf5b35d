# tcf scene 'thesis_fig_7_1_4c' (4 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_4c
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
  size: [0.132, 0.0525, 0.0695]
  position: [0.54021, -0.01636, 0.03475]
  rpy: [0.0, 0.0, 0.09634]
  color: [0.92, 0.92, 0.92, 1.0]
  mass: 0.3254
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.138, 0.0325, 0.078]
  position: [0.57165, -0.07149, 0.039]
  rpy: [0.0, 0.0, 0.00022]
  color: [0.95, 0.6, 0.7, 1.0]
  mass: 0.1677
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.0555, 0.049, 0.0855]
  position: [0.52679, -0.13257, 0.04275]
  rpy: [0.0, 0.0, 2.09929]
  color: [0.15, 0.65, 0.2, 1.0]
  mass: 0.1152
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.0475, 0.034, 0.059]
  position: [0.52668, -0.1343, 0.115]
  rpy: [0.0, 0.0, 1.94471]
  color: [0.85, 0.12, 0.12, 1.0]
  mass: 0.0431
  friction: 0.8
  material: diffuse
