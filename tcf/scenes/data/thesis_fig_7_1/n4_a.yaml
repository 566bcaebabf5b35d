# tcf scene 'thesis_fig_7_1_4a' (4 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_4a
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
  size: [0.141, 0.0515, 0.079]
  position: [0.48361, -0.14945, 0.0395]
  rpy: [0.0, 0.0, -0.35855]
  color: [0.45, 0.05, 0.1, 1.0]
  mass: 0.2874
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.1195, 0.041, 0.096]
  position: [0.51462, -0.08995, 0.048]
  rpy: [0.0, 0.0, -0.39332]
  color: [0.55, 0.25, 0.75, 1.0]
  mass: 0.2374
  friction: 0.8
  material: diffuse
- name: obj2
  shape: cylinder
  size: [0.0315, 0.0315, 0.058]
  position: [0.59698, -0.14025, 0.029]
  rpy: [0.0, 0.0, 0.0]
  color: [0.1, 0.75, 0.8, 1.0]
  mass: 0.0309
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.1225, 0.048, 0.0555]
  position: [0.58044, -0.05129, 0.02775]
  rpy: [0.0, 0.0, -0.43103]
  color: [0.95, 0.5, 0.1, 1.0]
  mass: 0.1975
  friction: 0.8
  material: diffuse
