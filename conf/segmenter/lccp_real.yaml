# LCCP for real depth sensors (selected by `perception=real`, or `segmenter=lccp_real` alone): a concavity
# tolerance of 10 deg instead of 2, so a real Kinect's depth noise and quantisation steps at 1-1.5 m do not
# read as concave seams across flat faces. mOSD learn (16 real frames, tcf-bench bench=segmentation, with
# the rest of perception=real): 90.0 % of objects at IoU >= 0.5 and 1.57 segments per object at 2 deg,
# 97.5 % and 1.20 at 10 (8 and 15 deg: 97.5 %, 1.25 and 1.20). On our simulated clutter
# (plugins/tcf-segmenters/benchmarks/segmentation_quality.py) 10 deg gives 85.0 % against the default's
# 94.4 %, hence a preset and not a new default. docs/perception.md has the tables.
defaults:
  - lccp
  - _self_

concavity_tolerance_deg: 10.0
