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
  sweep:
    dir: multirun/thesis_fig_7_8
    subdir: ${hydra.job.override_dirname}
  sweeper:
    params:
      strategy: symbolic,reactive
      seed: range(0,5)
