# Thesis Fig. 7.8 / Ch. 7, third experiment: "Figure 7.8 shows one example comparing both
# solutions for a 5 object scene. In the figure, the lower-right yellow object is the
# candidate target. Observe that in this case the reactive approach requires 5 actions to
# grasp it (Fig. 7.8a), while with our approach (Fig. 7.8b) 2 actions suffice."
# The figure's pictures are not in the text; this layout is built so that the text's story can
# happen: the yellow box (lower right = nearest the robot) lies across the near end of a long
# central box (`hub`, along x), 15 mm from it, so the hub blocks the yellow box's grasp (its far
# finger) but not its pushes along its own length (+-y). The hub is boxed in: two boxes side by
# side with it (15 mm gaps: mutual grasp blocks, its cross pushes blocked), one across its far
# end (its forward push blocked) and the yellow box behind it (its backward pushing pose).
# Perceived (seed 0): the symbolic plan starts (push yellow) (grasp yellow): 2 actions to the
# target. The reactive strategy does not move its target: to free the yellow box it must free
# the hub, so it moves the far box and then the hub first.
# Approximated: sizes and colours are not in the text. World frame, metres, radians.
defaults: [base, _self_]

name: thesis_fig_7_8
generator: fixed
objects:
  - name: hub
    shape: box
    size: [0.16, 0.045, 0.06]
    position: [0.54, -0.06, 0.03]
    rpy: [0.0, 0.0, 0.0]
    color: [0.15, 0.30, 0.85, 1.0]
    mass: 0.3
  - name: left
    shape: box
    size: [0.12, 0.045, 0.07]
    position: [0.56, 0.0005, 0.035]
    rpy: [0.0, 0.0, 0.0]
    color: [0.85, 0.12, 0.12, 1.0]
    mass: 0.3
  - name: right
    shape: box
    size: [0.12, 0.045, 0.07]
    position: [0.56, -0.1205, 0.035]
    rpy: [0.0, 0.0, 0.0]
    color: [0.15, 0.65, 0.20, 1.0]
    mass: 0.3
  - name: far
    shape: box
    size: [0.12, 0.045, 0.06]
    position: [0.6575, -0.06, 0.03]
    rpy: [0.0, 0.0, 1.5707963267948966]
    color: [0.55, 0.35, 0.20, 1.0]
    mass: 0.3
  - name: yellow
    shape: box
    size: [0.11, 0.045, 0.05]
    position: [0.4225, -0.06, 0.025]
    rpy: [0.0, 0.0, 1.5707963267948966]
    color: [0.95, 0.85, 0.15, 1.0]
    mass: 0.25
