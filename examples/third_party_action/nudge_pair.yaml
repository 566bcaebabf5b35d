# A scene where the cheapest first action is a nudge (tcf scene.file=examples/third_party_action/nudge_pair.yaml).
# Two short boxes lie side by side, 1.2 cm apart: closer than the grasp clearance (2 cm), so
# each blocks the other's grasp and no grasp is possible first. As perceived (PyBullet, the
# default Kinect, lccp and coal): every push of the taller black box and the cross pushes of
# the red box are blocked (block_push); pushing the red box along its length (dir1/dir2) is
# free but dear (its pushing pose is 1-3 cm from the black box: push cost 16-17 with k = 100,
# n = 5 cm). So with actions=[grasp,push,nudge] every optimal plan starts with
# (nudge <red box> dir1|dir2): cost 2 + two grasps = 4, against 16 + 2 with a push.
name: nudge_pair
generator: fixed
objects:
  - name: black_box
    shape: box
    size: [0.06, 0.045, 0.07]
    position: [0.55, 0.0285, 0.035]
    rpy: [0.0, 0.0, 0.0]
    color: [0.08, 0.08, 0.08, 1.0]
    mass: 0.25
  - name: red_box
    shape: box
    size: [0.06, 0.05, 0.06]
    position: [0.55, -0.031, 0.03]
    rpy: [0.0, 0.0, 0.0]
    color: [0.85, 0.12, 0.12, 1.0]
    mass: 0.25
