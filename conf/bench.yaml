# tcf-bench: the main config (conf/config.yaml) plus the benchmark to run (`bench=state`,
# `bench=perception`) and its parameters (`bench.repetitions=3`, ...).
defaults:
  - config
  - bench: state
  - _self_

hydra:
  job:
    name: tcf-bench
