# tcf-plan's primary config: plan once from a symbolic state file (see tcf/planning/state.py).
# `tcf-plan state=FILE.json [planner=NAME] [planner.KEY=VALUE]`; the planners' structured
# configs come from the registry (`tcf-plugins` lists them), presets from conf/planner/.
defaults:
  - planner: native
  - override hydra/job_logging: tcf
  - override hydra/hydra_logging: tcf
  - _self_

state: ???  # path of the JSON state file (relative to the working directory)
actions: null  # action kinds of the domain, e.g. [grasp,push,nudge]; null: the file's "actions", else [grasp,push]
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
    name: tcf-plan
    chdir: false
