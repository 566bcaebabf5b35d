# Thesis Fig. 4.31 / Sec. 4.4.3 (predicate `on`): "Figure 4.31a shows a scene where o_0 is
# on top of o_1" -- "the object o0 occludes a portion of object o1. The projections onto the
# table plane of o0 and o1 form respectively the sets of point P_0 and P_1 ... The set P_0
# intersects the convex hull C_{P_1} of P_1, whereas the P_1 does not intersect the convex
# hull C_{P_0} of P_0". Expected: (on o0 o1), and not (on o1 o0).
# Approximated: the text gives no sizes, colours or pose. Two boxes: the top one (thesis o0)
# lies wholly inside the footprint of the bottom one (thesis o1), off-centre along o1's length
# so part of o1's top stays visible, turned 0.15 rad relative to it. Sizes and colours follow
# the stack of Fig. 4.29 ("a black juice box supported by the red box"); both boxes are 4-6.5 cm
# wide, inside the gripper's 3-7 cm range (Sec. 1.5). World frame, metres, radians.
defaults: [base, _self_]

name: thesis_fig_4_31
generator: fixed
objects:
  - name: thesis_o1          # the red box underneath
    shape: box
    size: [0.14, 0.065, 0.05]
    position: [0.52, -0.04, 0.025]
    rpy: [0.0, 0.0, 0.35]
    color: [0.85, 0.12, 0.12, 1.0]
    mass: 0.25
  - name: thesis_o0          # the black juice box standing on it (bottom at z = 0.05, its top)
    shape: box
    size: [0.065, 0.04, 0.10]
    position: [0.538788, -0.033143, 0.10]   # o1's centre + 2 cm along o1's length
    rpy: [0.0, 0.0, 0.5]
    color: [0.08, 0.08, 0.08, 1.0]
    mass: 0.2
