# tcf scene 'thesis_fig_7_1_4b' (4 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_4b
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
  size: [0.099, 0.0405, 0.0915]
  position: [0.60173, -0.0641, 0.04575]
  rpy: [0.0, 0.0, 1.02951]
  color: [0.1, 0.12, 0.4, 1.0]
  mass: 0.2509
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.0915, 0.04, 0.076]
  position: [0.55308, -0.01817, 0.038]
  rpy: [0.0, 0.0, 1.10939]
  color: [0.5, 0.55, 0.1, 1.0]
  mass: 0.1334
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.0575, 0.0395, 0.099]
  position: [0.4537, -0.10327, 0.0495]
  rpy: [0.0, 0.0, 0.81571]
  color: [0.05, 0.45, 0.42, 1.0]
  mass: 0.1282
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.141, 0.055, 0.0985]
  position: [0.50183, -0.14772, 0.04925]
  rpy: [0.0, 0.0, 0.88237]
  color: [0.45, 0.05, 0.1, 1.0]
  mass: 0.3126
  friction: 0.8
  material: diffuse
