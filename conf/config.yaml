# tcf's primary config. Each group selects a registered plugin by name (see `tcf-plugins`);
# `tcf --cfg job` prints the composed config, `tcf GROUP=NAME GROUP.KEY=VALUE` overrides it.
# `rules=thesis` sets the thesis's literal rules, `rules=tcf` (the default) tcf's (docs/rules.md).
defaults:
  - schema: tcf
  - sensor: kinect
  - segmenter: lccp
  - collision: coal
  - planner: native
  - reachability: ik
  - robot: pybullet
  - strategy: symbolic
  - predictor: geometric
  - scene: default
  - faults: none
  # after the schema: the rules preset sets loop.*, state.* and perception.* keys (conf/rules/)
  - rules: tcf
  # after the rules: `perception=real` sets the segmenter and perception.* for real sensors (conf/perception/)
  - perception: null
  - override hydra/job_logging: tcf
  - override hydra/hydra_logging: tcf
  - _self_

seed: 0

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  callbacks:
    # single runs: the run folder must be writable; a `tcf` episode's must hold no other run (tcf/rundir.py)
    tcf_run_dir_guard:
      _target_: tcf.rundir.RunDirGuard
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    name: tcf
    chdir: false
