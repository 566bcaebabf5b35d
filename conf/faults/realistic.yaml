# Fault injection at the levels of the thesis's Sec. 7 trials (tcf/faults.py; `tcf faults=realistic`,
# any level can still be overridden: faults.grasp_slip=0.2). The push and grasp levels are the
# issue-7 acceptance levels; the rarer faults are set so an episode meets one now and then.
#   push_noise 1 cm / 0.1 rad (about 6 deg): pushed boxes in PyBullet end 1-2.5 cm past the push
#     and a few degrees turned; the thesis saw "slightly different" trajectories (Sec. 7).
#   grasp_slip 0.1: round objects "some times" slipped (Fig. 7.3) - one grasp in ten.
#   neighbour_push 0.1: the gripper brushed a neighbour (Fig. 7.2), 2 cm along the push.
defaults: [base, _self_]
push_noise: 0.01
push_noise_rotation: 0.1
grasp_slip: 0.1
neighbour_push: 0.1
segmentation_split: 0.03
segmentation_merge: 0.03
missed_capture: 0.03
planner_timeout: 0.02
ik_failure: 0.02
