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
  size: [0.119, 0.056, 0.078]
  position: [0.52975, 0.11133, 0.039]
  rpy: [0.0, 0.0, 0.51585]
  color: [0.92, 0.92, 0.92, 1.0]
  mass: 0.3304
  friction: 0.8
  material: diffuse
- name: obj1
  shape: cylinder
  size: [0.0475, 0.0475, 0.0605]
  position: [0.49255, 0.17692, 0.03025]
  rpy: [0.0, 0.0, 0.0]
  color: [0.05, 0.45, 0.42, 1.0]
  mass: 0.0703
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.076, 0.039, 0.051]
  position: [0.43565, 0.02925, 0.0255]
  rpy: [0.0, 0.0, 0.35244]
  color: [0.08, 0.08, 0.08, 1.0]
  mass: 0.0808
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.1185, 0.0525, 0.085]
  position: [0.58804, -0.0414, 0.0425]
  rpy: [0.0, 0.0, -0.41771]
  color: [0.15, 0.3, 0.85, 1.0]
  mass: 0.2724
  friction: 0.8
  material: diffuse
- name: obj4
  shape: box
  size: [0.063, 0.0455, 0.1]
  position: [0.55823, -0.1044, 0.05]
  rpy: [0.0, 0.0, -0.32205]
  color: [0.55, 0.25, 0.75, 1.0]
  mass: 0.1498
  friction: 0.8
  material: diffuse
- name: obj5
  shape: cylinder
  size: [0.033, 0.033, 0.045]
  position: [0.56677, -0.16335, 0.0225]
  rpy: [0.0, 0.0, 0.0]
  color: [0.95, 0.5, 0.1, 1.0]
  mass: 0.0233
  friction: 0.8
  material: diffuse
