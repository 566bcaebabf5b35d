# @package _global_
# tcf's rules, the default (`rules: tcf` in conf/config.yaml): the values of the config
# dataclasses (tcf/config.py LoopConfig, tcf/state/config.py StateConfig,
# tcf/perception/config.py PerceptionConfig), restated here key for key with conf/rules/thesis.yaml
# so that `rules=thesis` and `rules=tcf` set the same keys. Where they differ, the README's rules
# table says why in one line and docs/rules.md with the measurements.
loop:
  relational_subgoals: true
  grasp_width_margin: 0.004
  push_tipping_friction: 0.5
  min_grip_depth: 0.01
  table_edge_margin: 0.04
  last_resorts: [shove, tipping]
  release_over_pile: true
state:
  palm_clearance: 0.005
  raised_grasp_min_hold: 0.015
  min_push_steps: 1
  max_push_length: 0.45
  push_contact_tolerance: 0.005
  push_approach_step: 0.01
  on_margin: 0.003
  on_min_fraction: 0.15
  on_height_margin: 0.003
  predicted_overshoot: 0.02
  end_at_centroid: false
  tip_clearance: 0.005
  gripper:
    opening_width: 0.08
perception:
  directions_from_outline: true
  merge_sliver_thickness: 0.02
  split_color_delta: 30.0
