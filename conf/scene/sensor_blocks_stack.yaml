# Thesis Sec. 4.2.3, 1st experiment (Fig. 4.19), the sensor study's cluttered scene: "three
# small blocks and a flipped over jar. One block is on top of another, and the remaining
# objects are very close each other." Used by `tcf-bench bench=sensors`: the purple block on
# the yellow one is the `on` fact the perception must recover ("the perception subsystem is
# capable of understanding that the purple object is on top of the yellow one"), from every
# sensor's cloud.
# Approximated: sizes, colours and poses are not in the text; all bodies are diffuse (the
# jar's metal is the third experiment, sensor_metal_jar), the jar is a solid cylinder. Gaps
# between neighbours are 1-2 cm. World frame, metres, radians.
defaults: [base, _self_]

name: sensor_blocks_stack
generator: fixed
objects:
  - name: yellow_block       # underneath
    shape: box
    size: [0.08, 0.06, 0.04]
    position: [0.52, -0.02, 0.02]
    rpy: [0.0, 0.0, 0.2]
    color: [0.95, 0.85, 0.15, 1.0]
    mass: 0.2
  - name: purple_block       # standing on the yellow block (bottom at z = 0.04, its top)
    shape: box
    size: [0.045, 0.04, 0.035]
    position: [0.525, -0.018, 0.0575]
    rpy: [0.0, 0.0, -0.3]
    color: [0.55, 0.20, 0.70, 1.0]
    mass: 0.1
  - name: green_block
    shape: box
    size: [0.05, 0.045, 0.05]
    position: [0.53, 0.058, 0.025]
    rpy: [0.0, 0.0, 0.0]
    color: [0.15, 0.65, 0.20, 1.0]
    mass: 0.15
  - name: jar                # flipped over: a cylinder standing on its lid
    shape: cylinder
    size: [0.065, 0.065, 0.08]
    position: [0.435, -0.015, 0.04]
    rpy: [0.0, 0.0, 0.0]
    color: [0.85, 0.12, 0.12, 1.0]
    mass: 0.15
