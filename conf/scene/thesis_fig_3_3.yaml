# Thesis Fig. 3.3 / Sec. 3.5 (backtracking): "Unfeasible plan due to reachability
# constraints. In this case the planner returns as action to execute grasping or pushing away
# the white cup (highlighted by a red circle) but it is out the configuration space of the
# robot and there exist no plan for that problem." -- "the robot cannot grasp the black or red
# box because the gripper would collide, and the same for pushing them. It has to interact
# with the white cup in order to make space to move the other objects and then grasp them."
# First plan: "(grasp o2), (push o0 dir1), (grasp o1), (grasp o0)"; then
# (ik_unfeasible_grasp o2), replan "(push o2 dir1), (grasp o2), ...", (ik_unfeasible_dir o2
# dir1), ... "until there exists no solution", and o2 is dropped from the goal (sub-goals).
# Layout: thesis o2 = the white cup; o0/o1 = the black and red boxes (the text does not say
# which is which). The boxes lie side by side 5 mm apart (each blocks the other's grasp and
# cross pushes), their far ends 4 cm short of the cup: pushing a box away from the robot hits
# the cup, pushing it towards the robot needs the gripper 5 cm beyond its far end, inside the
# cup. The cup is graspable as far as collisions go (its fingers stay >= 2 cm from the boxes),
# so the first plan grasps it, but it stands 0.86 m from the robot base: beyond a Franka
# Panda's top-down reach (about 0.8 m at table height; 0.855 m arm reach), while the boxes'
# centres are 0.715 m away, inside the comfortable 0.30-0.72 m. It is still on the table
# (table x 0.25..1.05).
# Approximated: sizes, colours and poses are not in the text; the cup is a solid cylinder.
# The cup is nearer than x ~ 0.98 so that it can block pushes of reachable boxes. As in the
# thesis, once the cup is dropped from the goal the boxes stay blocked by it.
defaults: [base, _self_]

name: thesis_fig_3_3
generator: fixed
objects:
  - name: black_box
    shape: box
    size: [0.15, 0.045, 0.07]
    position: [0.715, 0.025, 0.035]
    rpy: [0.0, 0.0, 0.0]
    color: [0.08, 0.08, 0.08, 1.0]
    mass: 0.25
  - name: red_box
    shape: box
    size: [0.15, 0.05, 0.06]
    position: [0.715, -0.0275, 0.03]
    rpy: [0.0, 0.0, 0.0]
    color: [0.85, 0.12, 0.12, 1.0]
    mass: 0.25
  - name: white_cup
    shape: cylinder
    size: [0.065, 0.065, 0.10]
    position: [0.8625, 0.0, 0.05]
    rpy: [0.0, 0.0, 0.0]
    color: [0.92, 0.92, 0.92, 1.0]
    mass: 0.15
