# @package _global_
# symbolic vs grasp_only vs reactive on seeded clutter of 3-10 objects x 20 seeds (480 episodes):
#   tcf-bench -m experiment=strategies hydra/launcher=joblib hydra.launcher.n_jobs=2
# Smaller: add `bench.num_objects=range(3,8) seed=range(0,10)` (command-line values win over the
# sweep below). Every job's folder is named after its overrides, so rerunning the command after
# an interruption redoes only the unfinished jobs; results.csv / results.md / *.png are written
# into hydra.sweep.dir when the sweep ends (or: tcf-bench bench=clearing bench.aggregate=DIR).
defaults:
  - override /bench: clearing

bench:
  experiment: strategies
  scene_set: clutter

hydra:
  sweep:
    dir: multirun/strategies
    subdir: ${hydra.job.override_dirname}
  sweeper:
    params:
      strategy: symbolic,grasp_only,reactive
      bench.num_objects: range(3,11)
      seed: range(0,20)
