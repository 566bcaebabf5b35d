# @package _global_
# Perception for a real depth sensor (`tcf-perceive perception=real ...`, `tcf-bench perception=real`).
# Without it the defaults are tuned on tcf's simulated Kinect. Measured on the 16 real Kinect frames of
# mOSD learn (tcf-bench bench=segmentation; docs/perception.md): defaults 65.0 % of objects at IoU >= 0.5
# with 2.65 segments per object, this preset 95.0 % with 1.18.
defaults:
  - override /segmenter: lccp_real

perception:
  # Printed boxes are many colours: the colour split cut them into pieces (mOSD learn, segmenter=lccp_real:
  # 75.0 % -> 87.5 % at IoU >= 0.5 and 1.65 -> 1.30 segments per object when off).
  split_color_delta: 0
  # Touching pieces of one colour are one object (a box cut at a noisy edge, a bowl at its rim): 87.5 % ->
  # 90.0 % and 1.30 -> 1.25; any value from 4 to 12 gives the same, 16 merged two objects (85.0 %).
  merge_color_delta: 8.0
  # One object's parts on both sides of a nearer one (organized camera-frame clouds; tcf.perception.occlusion):
  # 90.0 % -> 95.0 % and 1.25 -> 1.18 (mOSD's occluded objects: 75 % -> 100 %); 30 to 60 give the same, 20
  # joined one of the three pairs. The occlusion test (a nearer segment fills the gap) is the guard, not the colour.
  merge_occluded_delta: 30.0
