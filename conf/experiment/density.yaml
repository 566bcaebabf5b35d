# @package _global_
# Dense and packed clutter (issue 16): symbolic vs reactive, the same action set, on seeded
# clutter and packed blocks of 3-12 objects x 30 seeds (600 episodes):
#   tcf-bench -m experiment=density hydra/launcher=joblib hydra.launcher.n_jobs=2
# Smaller: add `bench.num_objects=3,5 seed=range(0,5)` (command-line values win over the sweep
# below). Job folders are named after their overrides, so rerunning after an interruption
# redoes only the unfinished and failed jobs; results.csv / results.md / plots land in
# hydra.sweep.dir when the sweep ends.
defaults:
  - override /bench: clearing

bench:
  experiment: density

hydra:
  job:
    config:
      override_dirname:
        exclude_keys: [bench.resume, bench.plots, bench.aggregate]
  sweep:
    dir: multirun/density
    subdir: ${hydra.job.override_dirname}
  sweeper:
    params:
      bench.scene_set: clutter,packed
      strategy: symbolic,reactive
      bench.num_objects: 3,5,7,9,12
      seed: range(0,30)
