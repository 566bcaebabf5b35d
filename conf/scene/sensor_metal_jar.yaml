# Thesis Sec. 4.2.3, 3rd experiment (Fig. 4.21): "flipped over metallic jar": "the Kinect sees
# nicely the object but the circular edges are missed"; the stereo system sees the whole top
# surface but the reflection "causes some pixel to be saturated" and false matches. Used by
# `tcf-bench bench=sensors`: a specular cylinder (material: specular) standing on its lid
# beside two diffuse blocks.
# Approximated: the text gives no sizes or poses; the jar is a solid cylinder of 7 cm
# diameter (graspable). World frame, metres, radians.
defaults: [base, _self_]

name: sensor_metal_jar
generator: fixed
objects:
  - name: metal_jar
    shape: cylinder
    size: [0.07, 0.07, 0.10]
    position: [0.52, 0.0, 0.05]
    rpy: [0.0, 0.0, 0.0]
    color: [0.78, 0.78, 0.80, 1.0]
    mass: 0.2
    material: specular
  - name: red_block
    shape: box
    size: [0.05, 0.045, 0.045]
    position: [0.52, 0.07, 0.0225]
    rpy: [0.0, 0.0, 0.25]
    color: [0.85, 0.12, 0.12, 1.0]
    mass: 0.15
  - name: blue_block
    shape: box
    size: [0.06, 0.04, 0.05]
    position: [0.445, -0.04, 0.025]
    rpy: [0.0, 0.0, -0.3]
    color: [0.15, 0.30, 0.85, 1.0]
    mass: 0.15
