# @package _global_
# symbolic vs grasp_only vs reactive on seeded clutter of 3-10 objects x 20 seeds (480 episodes):
#   tcf-bench -m experiment=strategies hydra/launcher=joblib hydra.launcher.n_jobs=2
# Smaller: add `bench.num_objects=range(3,8) seed=range(0,10)` (command-line values win over the
# sweep below). Every job's folder is named after its overrides, so rerunning the command after
# an interruption redoes only the unfinished jobs; results.csv / results.md / *.png are written
# into hydra.sweep.dir when the sweep ends (or: tcf-bench bench=clearing bench.aggregate=DIR).
# The scene is `clutter` (the generator's own mix: stacks with probability 0.2, two clusters), not
# `default` (one stack and two touching pairs at every size): with 3 objects the latter leaves
# no object that any strategy can free.
defaults:
  - override /bench: clearing
  - override /scene: clutter

bench:
  experiment: strategies
  scene_set: clutter

hydra:
  job:
    config:
      override_dirname:
        # not part of a job's identity: rerunning with them finds the same folders
        exclude_keys: [bench.resume, bench.plots, bench.aggregate]
  sweep:
    dir: multirun/strategies
    subdir: ${hydra.job.override_dirname}
  sweeper:
    params:
      strategy: symbolic,grasp_only,reactive
      bench.num_objects: range(3,11)
      seed: range(0,20)
