# Thesis Sec. 4.2.3, 2nd experiment (Fig. 4.20, and Fig. 4.3): "a transparent plastic bottle";
# "the transparent surface of the bottle is not seen by the Kinect's IR camera but it sees
# directly the table below. Instead the stereo system can see it because it relies only on RGB
# information." Used by `tcf-bench bench=sensors`: a transparent cylinder (the bottle,
# material: transparent) standing among three diffuse blocks.
# Approximated: the text gives no sizes or poses; the bottle is a plain cylinder of 6.5 cm
# diameter (graspable) without a label. World frame, metres, radians.
defaults: [base, _self_]

name: sensor_bottle
generator: fixed
objects:
  - name: bottle
    shape: cylinder
    size: [0.065, 0.065, 0.18]
    position: [0.52, 0.0, 0.09]
    rpy: [0.0, 0.0, 0.0]
    color: [0.80, 0.90, 0.95, 1.0]
    mass: 0.05
    material: transparent
  - name: blue_block
    shape: box
    size: [0.05, 0.05, 0.05]
    position: [0.52, 0.075, 0.025]
    rpy: [0.0, 0.0, 0.3]
    color: [0.15, 0.30, 0.85, 1.0]
    mass: 0.15
  - name: orange_block
    shape: box
    size: [0.06, 0.04, 0.04]
    position: [0.44, -0.045, 0.02]
    rpy: [0.0, 0.0, -0.2]
    color: [0.95, 0.50, 0.15, 1.0]
    mass: 0.15
  - name: green_block
    shape: box
    size: [0.04, 0.04, 0.06]
    position: [0.60, -0.065, 0.03]
    rpy: [0.0, 0.0, 0.0]
    color: [0.15, 0.65, 0.20, 1.0]
    mass: 0.15
