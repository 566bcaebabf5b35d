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
  # `tcf --help` (tcf/cli/help.py fills in the groups and the plugins installed here)
  help:
    template: |-
      tcf: one table-clearing episode (thesis Alg. 1). A simulated robot captures the table with a
      depth sensor, segments the cloud into objects, plans pushes and grasps symbolically, checks
      the first action geometrically, executes it and repeats until the table is clear or a stop
      rule fires. The run folder gets the first capture, trace.json, summary.json and an image per
      iteration; the last stdout line is the summary as JSON.

      Usage: tcf [GROUP=NAME ...] [KEY=VALUE ...]        a sweep: tcf -m KEY=A,B ...

      Groups (GROUP=NAME, * the default; `tcf-plugins` shows where each backend comes from):
      ${tcf.help_groups:robot,sensor,segmenter,collision,planner,reachability,strategy,predictor,scene,rules,perception,faults}
        actions       action kinds planned, a list (default [grasp,push]): ${tcf.help_names:action}

      Keys: seed=N (every random choice), scene.num_objects=N, loop.max_iterations=N,
      loop.episode_time_limit=SECONDS, GROUP.KEY=VALUE (a backend's own keys), hydra.run.dir=DIR.

      Examples:
        tcf                                                   # the default scene, seed 0
        tcf scene=clutter scene.num_objects=5 seed=3          # a seeded clutter of 5 objects
        tcf planner=fast_downward collision=fcl rules=thesis  # other backends, the thesis's rules
        tcf -m seed=0,1 loop.images=false                     # a sweep: one episode per seed
        tcf --cfg job scene=packed                            # print the composed config, run nothing

      More: `tcf --cfg job` prints every key with its value, `tcf --version` the versions,
      `tcf --hydra-help` Hydra's flags; docs/episode.md, docs/configuration.md, docs/rules.md.
