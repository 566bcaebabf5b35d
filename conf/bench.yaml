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
