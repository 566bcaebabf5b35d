# tcf-perceive: the main config (conf/config.yaml) plus `input` and `output_dir`.
# `tcf-perceive input=FILE` is shorthand for `input.file=FILE`.
defaults:
  - config
  - override schema: perceive
  - _self_

hydra:
  job:
    name: tcf-perceive
