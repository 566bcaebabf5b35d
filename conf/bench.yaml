# tcf-bench: the main config (conf/config.yaml) plus the benchmark to run (`bench=state`,
# `bench=perception`, `bench=planning`, `bench=clearing`) and its parameters
# (`bench.repetitions=3`, ...). `experiment=NAME` (conf/experiment/) selects a prepared sweep
# of bench=clearing: run it with `tcf-bench -m experiment=NAME`.
defaults:
  - config
  - bench: state
  - experiment: null
  - _self_

hydra:
  job:
    name: tcf-bench
  callbacks:
    # After a multirun: aggregate the bench=clearing jobs of the sweep folder (results.csv,
    # results.md, plots); does nothing for sweeps of the other benchmarks.
    clearing_aggregate:
      _target_: tcf.bench.clearing.AggregateCallback
  # `tcf-bench --help` (tcf/cli/help.py fills in the benchmarks and experiments)
  help:
    template: |-
      tcf-bench: the benchmarks. Each prints a table, writes bench.json and bench.md to the run
      folder and prints its figures as one JSON line; a benchmark's parameters are keys of the
      bench group (bench.repetitions=3). bench=clearing runs one clearing episode per sweep job;
      `tcf-bench -m experiment=NAME` runs a prepared sweep of them and aggregates the jobs into
      results.csv, results.md and plots in the sweep folder.

      Usage: tcf-bench bench=NAME [bench.KEY=VALUE ...]    or    tcf-bench -m experiment=NAME [...]

      Groups (GROUP=NAME, * the default):
      ${tcf.help_groups:bench,experiment}
      Every group of `tcf --help` (robot, sensor, scene, ...) applies too.

      Examples:
        tcf-bench bench=state bench.sizes=[4] bench.repetitions=1       # the collision backends
        tcf-bench bench=planning bench.sizes=[4,8] bench.planners=[native,fast_downward]
        tcf-bench bench=perception bench.seeds=[0] bench.segmenters=[lccp]
        tcf-bench -m experiment=strategies bench.num_objects=3 seed=0   # a sweep, aggregated
        tcf-bench --cfg job bench=clearing                              # a benchmark's keys

      More: `tcf-bench --cfg job bench=NAME` prints every key, `--version` the versions,
      `--hydra-help` Hydra's flags (launchers: hydra/launcher=joblib); docs/experiments.md,
      docs/results.md.
