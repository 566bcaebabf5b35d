# @package _global_
# Perception for a real depth sensor (`tcf-perceive perception=real ...`, `tcf-bench perception=real`).
# Without it the defaults are tuned on tcf's simulated Kinect. Measured on the 16 real Kinect frames of
# mOSD learn (tcf-bench bench=segmentation; docs/perception.md): defaults 65.0 % of objects at IoU >= 0.5
# with 2.65 segments per object, this preset 97.5 % with 1.20. Each step below, the others as here:
defaults:
  - override /segmenter: lccp_real

perception:
  # Printed boxes are many colours: the colour split cut them into pieces (70.0 % -> 87.5 % at IoU >= 0.5,
  # 1.90 -> 1.43 segments per object when off, before the two merges below).
  split_color_delta: 0
  # Touching pieces of one colour are one object (a box cut at a noisy edge, a cup at its rim): 87.5 % ->
  # 92.5 % and 1.43 -> 1.27 (before the occlusion merge); with it 4 gives 92.5 %, 8 and 12 give 97.5 %.
  merge_color_delta: 8.0
  # One object's parts on both sides of a nearer one (organized camera-frame clouds; tcf.perception.occlusion):
  # 92.5 % -> 97.5 % and 1.27 -> 1.20 (mOSD's occluded objects: all 8 at IoU >= 0.5); 30 and 60 the same.
  # The occlusion test (a nearer segment fills the gap) is the guard, not the colour.
  merge_occluded_delta: 30.0
