# @package _global_
# The thesis's third experiment (Ch. 7, Fig. 7.8): symbolic vs reactive on the five-object
# comparison scene (thesis: 2 vs 5 actions to grasp the lower-right yellow object). The
# reactive strategy draws among equally blocked targets with the seed, hence 5 seeds:
#   tcf-bench -m experiment=thesis_fig_7_8 hydra/launcher=joblib hydra.launcher.n_jobs=2
defaults:
  - override /bench: clearing
  - override /scene: thesis_fig_7_8

bench:
  experiment: thesis_fig_7_8
  scene_set: scene
  target_object: yellow

hydra:
  job:
    config:
      override_dirname:
        # not part of a job's identity: rerunning with them finds the same folders
        exclude_keys: [bench.resume, bench.plots, bench.aggregate]
  sweep:
    dir: multirun/thesis_fig_7_8
    subdir: ${hydra.job.override_dirname}
  sweeper:
    params:
      strategy: symbolic,reactive
      seed: range(0,5)
