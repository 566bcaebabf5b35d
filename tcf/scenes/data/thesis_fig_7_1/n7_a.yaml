# tcf scene 'thesis_fig_7_1_7a' (7 objects), written by tcf.scenes.write_scene.
# Frame: world (robot base, z up), metres, radians. Load it with scene.file=<this file>.
name: thesis_fig_7_1_7a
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
  size: [0.1055, 0.057, 0.07]
  position: [0.50917, 0.02252, 0.035]
  rpy: [0.0, 0.0, 1.17794]
  color: [0.15, 0.3, 0.85, 1.0]
  mass: 0.2653
  friction: 0.8
  material: diffuse
- name: obj1
  shape: box
  size: [0.0655, 0.064, 0.0645]
  position: [0.56895, -0.00279, 0.03225]
  rpy: [0.0, 0.0, 1.23027]
  color: [0.08, 0.08, 0.08, 1.0]
  mass: 0.1698
  friction: 0.8
  material: diffuse
- name: obj2
  shape: box
  size: [0.1345, 0.068, 0.0845]
  position: [0.44519, 0.05985, 0.04225]
  rpy: [0.0, 0.0, 1.16073]
  color: [0.1, 0.75, 0.8, 1.0]
  mass: 0.484
  friction: 0.8
  material: diffuse
- name: obj3
  shape: box
  size: [0.139, 0.0615, 0.0465]
  position: [0.47788, -0.1045, 0.02325]
  rpy: [0.0, 0.0, 1.19918]
  color: [0.05, 0.45, 0.42, 1.0]
  mass: 0.27
  friction: 0.8
  material: diffuse
- name: obj4
  shape: cylinder
  size: [0.043, 0.043, 0.066]
  position: [0.60416, 0.0547, 0.033]
  rpy: [0.0, 0.0, 0.0]
  color: [0.95, 0.6, 0.7, 1.0]
  mass: 0.0609
  friction: 0.8
  material: diffuse
- name: obj5
  shape: cylinder
  size: [0.048, 0.048, 0.087]
  position: [0.41808, -0.09351, 0.0435]
  rpy: [0.0, 0.0, 0.0]
  color: [0.55, 0.25, 0.75, 1.0]
  mass: 0.1028
  friction: 0.8
  material: diffuse
- name: obj6
  shape: box
  size: [0.0775, 0.058, 0.0845]
  position: [0.57301, 0.1139, 0.04225]
  rpy: [0.0, 0.0, -0.13771]
  color: [0.95, 0.5, 0.1, 1.0]
  mass: 0.1726
  friction: 0.8
  material: diffuse
