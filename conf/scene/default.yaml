# The default scene: a seeded, thesis-like clutter of 5 objects (tcf.scenes.clutter), the
# kind of scene of the thesis's Ch. 7 trials ("scenes with 3, 4, 5, 6 and 7 objects").
# With 5 objects, min_stacks: 1 and cluster_count: 2 the generator places one box on top
# of another (an `on` fact) and two blocked pairs: objects side by side across their widths
# at a 0..1.2 cm gap, so each one's open gripper collides with the other (block_grasp).
# The seed is the run's top-level `seed`.
defaults: [base, _self_]

name: default
generator: clutter
num_objects: 5
clutter:
  min_stacks: 1
  cluster_count: 2
