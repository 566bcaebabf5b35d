# LCCP for real depth sensors (selected by `perception=real`, or `segmenter=lccp_real` alone): coarser
# voxels and seeds and a looser concavity tolerance than the simulated-Kinect defaults, so a real
# Kinect's depth noise and quantisation steps at 1-1.5 m do not cut flat faces into patches.
# mOSD learn (16 real frames, tcf-bench bench=segmentation): objects at IoU >= 0.5 went from 82.5 %
# (2.20 segments per object) with the defaults to 87.5 % (1.30), both without the colour split or merge; on our
# simulated clutter (benchmarks/segmentation_quality.py) these values give 77.5 % against the defaults'
# 94.4 %, hence a preset and not new defaults. docs/perception.md has the tables.
defaults:
  - lccp
  - _self_

voxel_resolution: 0.0075
seed_resolution: 0.025
concavity_tolerance_deg: 10.0
