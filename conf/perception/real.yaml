# @package _global_
# Perception for a real depth sensor (`tcf-perceive perception=real ...`, `tcf-bench perception=real`).
# Without it the defaults are tuned on tcf's simulated Kinect. Measured on the 16 real Kinect frames of
# mOSD learn (tcf-bench bench=segmentation; docs/perception.md): defaults 65.0 % of objects at IoU >= 0.5
# with 2.65 segments per object, this preset 87.5 % with 1.30.
defaults:
  - override /segmenter: lccp_real

perception:
  # Printed boxes are many colours: the colour split cut them into pieces (mOSD learn: 75.0 % -> 87.5 %
  # at IoU >= 0.5 and 1.65 -> 1.30 segments per object when off, with segmenter=lccp_real).
  split_color_delta: 0
