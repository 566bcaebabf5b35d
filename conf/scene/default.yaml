# The default scene: a seeded, thesis-like clutter of 5 objects (tcf.scenes.clutter), the
# kind of scene of the thesis's Ch. 7 trials ("scenes with 3, 4, 5, 6 and 7 objects").
# With 5 objects, min_stacks: 1 and cluster_count: 2 the generator places one box on top
# of another (an `on` fact) and two blocked pairs: objects side by side across their widths
# at a 0..1.2 cm gap, so each one's open gripper collides with the other (block_grasp).
# It is one fixed scene, clutter seed 1 (cleared on 30 of 30 run seeds on PyBullet and on
# SAPIEN, README); the run's `seed` still drives the sensor noise and every other random choice. Seed 0's scene (scene.seed=0) is a
# tight cluster of three tall boxes whose grasps and untipped pushes all block one another,
# which the thesis's predicates cannot untangle. For seeded scene sets use scene=clutter
# (its scene seed follows `seed`) or scene.seed=N.
defaults: [base, _self_]

name: default
generator: clutter
num_objects: 5
seed: 1
clutter:
  min_stacks: 1
  cluster_count: 2
