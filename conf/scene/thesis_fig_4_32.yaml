# Thesis Fig. 4.32 / Sec. 4.4.4 (predicate `block_push`): "a scene with 3 objects". The text:
#   o0: "needs to be pushed 0.21 meters along dir1 to be graspable but it collides with o2, so
#   (block_push o2 o0 dir1)"; "o0 is collision-free along dir2 and it has to be pushed 0.06
#   meters to be graspable, but o2 collides with the gripper in the pushing pose, so
#   (block_push o2 o0 dir2)"; "(block_push o1 o0 dir3) and (block_push o1 o0 dir4)".
#   o1: "(block_push o0 o1 dir3), (block_push o0 o1 dir4), (block_push o2 o1 dir1) and
#   (block_push o2 o1 dir2)". o2: "only the pushing directions dir3 and dir4 are impeded ...
#   (block_push o0 o2 dir3), (block_push o0 o2 dir4), (block_push o1 o2 dir3) and
#   (block_push o1 o2 dir4)". Plan: "(push o2 dir1), (grasp o2), (push o0 dir1), (grasp o1),
#   (grasp o0)".
# Layout that makes those facts hold (dir1 of o0 = world +x here; signs of PCA axes are
# arbitrary, the facts are symmetric in dir1/dir2 and dir3/dir4):
#   * o0 and o1 lie side by side, parallel, 5 mm apart across their widths: each blocks the
#     other's grasp and both cross pushes (dir3: swept collision, dir4: pushing pose).
#   * o1 reaches 1.5 cm behind o0's centre and 14.5 cm ahead of it: with the gripper's 2 cm
#     palm half-depth and the 2 cm grasp clearance, o0 becomes graspable after 2 push steps of
#     3 cm backwards (0.06 m) or 7 steps forwards (0.21 m), as the text says.
#   * o2 lies across the front ends of both (its long axis along y, so its dir1/dir2 are free
#     and only its dir3/dir4 face o0 and o1): 8 mm in front of o1 (o1's dir1 push hits it, its
#     dir2 pushing pose 5 cm in front of o1 is inside it), 5.8 cm in front of o0 (o0's forward
#     push hits it, o0's backward pushing pose 5 cm in front of o0 collides with it, and o2
#     pushed towards the pair hits o1 at the first 3 cm step and o0 at the second).
#   * After o2 is gone, o0 pushed 0.21 m forwards clears o1 (and o1 then clears o0): the plan.
# Approximated: sizes and colours are not in the text; o0 is 19 cm long (the text's push
# lengths need o1 to reach 14.5 cm ahead of o0's centre while o0's front end stays within a
# pushing-pose distance of o2); the exact push lengths depend on the gripper model.
defaults: [base, _self_]

name: thesis_fig_4_32
generator: fixed
objects:
  - name: thesis_o0
    shape: box
    size: [0.19, 0.045, 0.06]
    position: [0.44, 0.03, 0.03]
    rpy: [0.0, 0.0, 0.0]
    color: [0.15, 0.65, 0.20, 1.0]
    mass: 0.3
  - name: thesis_o1
    shape: box
    size: [0.16, 0.05, 0.07]
    position: [0.505, -0.0225, 0.035]
    rpy: [0.0, 0.0, 0.0]
    color: [0.15, 0.30, 0.85, 1.0]
    mass: 0.3
  - name: thesis_o2
    shape: box
    size: [0.13, 0.05, 0.08]
    position: [0.614, 0.005, 0.04]
    rpy: [0.0, 0.0, 1.5707963267948966]   # long axis along world y, across the others' ends
    color: [0.95, 0.85, 0.15, 1.0]
    mass: 0.3
