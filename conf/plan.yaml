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
  # `tcf-plan --help` (tcf/cli/help.py fills in the planners installed here)
  help:
    template: |-
      tcf-plan: plan once from a symbolic state file (objects, facts, push costs, goal; tcf-perceive
      writes one) with the selected planner, check the plan against the reference semantics and
      print it with its cost. The run folder gets state.json, the planner's files (domain.pddl,
      problem.pddl, planner.log) and plan.json; the last stdout line is the result as JSON. Exit 0
      when the planner answered (solved, unsolvable or timeout), non-zero with one line otherwise.

      Usage: tcf-plan state=FILE.json [planner=NAME] [planner.KEY=VALUE ...] [actions=[grasp,push,...]]

      Groups (GROUP=NAME, * the default; `tcf-plugins` shows where each backend comes from):
      ${tcf.help_groups:planner}
        actions       action kinds of the domain, a list (default: the file's, else [grasp,push]):
                      ${tcf.help_names:action}

      Examples:
        tcf-perceive scene=clutter scene.num_objects=4 output_dir=out   # writes out/state.json
        tcf-plan state=out/state.json                                   # optimal A*, in-process
        tcf-plan state=out/state.json planner=fast_downward 'planner.search="astar(hmax())"'
        tcf-plan state=out/state.json planner=fast_downward_lama       # a preset (conf/planner/)
        tcf-plan state=out/state.json actions=[grasp,push,grasp_turned]

      More: `tcf-plan --cfg job planner=NAME` prints the planner's keys, `--version` the versions;
      the state format: docs/planning.md, tcf/planning/state.py.
