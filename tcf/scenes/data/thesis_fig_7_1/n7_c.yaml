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
  size: [0.0545, 0.0545, 0.059]
  position: [0.60158, 0.00049, 0.0295]
  rpy: [0.0, 0.0, 0.0]
  color: [0.15, 0.3, 0.85, 1.0]
  mass: 0.0886
  friction: 0.8
  material: diffuse
- name: obj1
  shape: cylinder
  size: [0.0425, 0.0425, 0.0575]
  position: [0.54778, 0.00553, 0.02875]
  rpy: [0.0, 0.0, 0.0]
  color: [0.45, 0.05, 0.1, 1.0]
  mass: 0.0375
  friction: 0.8
  material: diffuse
- name: obj2
  shape: cylinder
  size: [0.0515, 0.0515, 0.0445]
  position: [0.57608, 0.04772, 0.02225]
  rpy: [0.0, 0.0, 0.0]
  color: [0.15, 0.65, 0.2, 1.0]
  mass: 0.0607
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.056, 0.0335, 0.0305]
  position: [0.52707, -0.04613, 0.01525]
  rpy: [0.0, 0.0, -0.35152]
  color: [0.95, 0.5, 0.1, 1.0]
  mass: 0.037
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.128, 0.0365, 0.044]
  position: [0.51073, -0.08761, 0.022]
  rpy: [0.0, 0.0, -0.32484]
  color: [0.08, 0.08, 0.08, 1.0]
  mass: 0.1296
  friction: 0.8
  material: diffuse
- name: obj5
  shape: box
  size: [0.1095, 0.0365, 0.084]
  position: [0.4694, 0.0557, 0.042]
  rpy: [0.0, 0.0, 0.24884]
  color: [0.5, 0.55, 0.1, 1.0]
  mass: 0.2265
  friction: 0.8
  material: diffuse
- name: obj6
  shape: box
  size: [0.0685, 0.037, 0.0935]
  position: [0.47968, 0.01072, 0.04675]
  rpy: [0.0, 0.0, 0.20034]
  color: [0.95, 0.85, 0.15, 1.0]
  mass: 0.1166
  friction: 0.8
  material: diffuse
