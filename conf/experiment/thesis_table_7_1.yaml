# @package _global_
# The thesis's first experiment (Ch. 7, Fig. 7.1, Table 7.1): the symbolic strategy on the
# Fig. 7.1 scenes, 3-7 objects x 3 arrangements (15 episodes); results.md puts the thesis's
# Table 7.1 beside ours:
#   tcf-bench -m experiment=thesis_table_7_1 hydra/launcher=joblib hydra.launcher.n_jobs=2
defaults:
  - override /bench: clearing
  - override /strategy: symbolic

bench:
  experiment: thesis_table_7_1
  scene_set: thesis_fig_7_1
  reference: thesis_table_7_1

hydra:
  job:
    config:
      override_dirname:
        # not part of a job's identity: rerunning with them finds the same folders
        exclude_keys: [bench.resume, bench.plots, bench.aggregate]
  sweep:
    dir: multirun/thesis_table_7_1
    subdir: ${hydra.job.override_dirname}
  sweeper:
    params:
      bench.num_objects: 3,4,5,6,7
      bench.arrangement: 0,1,2
