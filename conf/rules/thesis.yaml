# @package _global_
# The thesis's rules as it writes them (`tcf rules=thesis`): Alg. 3 and Alg. 4 literally, Eq. 4.4.1
# only, the segments as the segmenter gives them, no physical pre-checks, no last resorts, the
# sub-goals of Sec. 3.5 only, the 7 cm gripper. conf/rules/tcf.yaml sets the same keys to tcf's
# values (the default); the README's rules table lists the keys where the two differ and
# docs/rules.md what each one changes and the measurements behind it. Command-line overrides
# win: `tcf rules=thesis state.push_contact_tolerance=0.005`.
loop:
  relational_subgoals: false  # Sec. 3.5: drop only objects whose five actions are unreachable
  grasp_width_margin: 0       # no grasp-width pre-check (0: off)
  push_tipping_friction: 0    # no tipping pre-check, hence no tipping fallback (0: off)
  min_grip_depth: 0           # no grip-depth pre-check (0: off)
  table_edge_margin: 0        # no table-edge pre-check (0: off)
  last_resorts: []            # no last resorts: no shove or tipping fallback (tcf.decision.last_resorts)
  release_over_pile: false    # Sec. 5.2: every object dropped at one pose, drop_height above the bin's centre
state:
  palm_clearance: 0.02        # Sec. 4.4.2: one 2 cm clearance around the whole open gripper
  raised_grasp_min_hold: 0    # Alg. 3: a grasp pose is where Sec. 5.2 puts it
  min_push_steps: 0           # Alg. 4: push until graspable, zero steps if it already is
  max_push_length: 0.45       # the thesis gives no bound; Alg. 4's loop needs one to end
  push_contact_tolerance: 0   # Alg. 4: the pushed hull as perceived
  push_approach_step: 0       # Alg. 4: the closed gripper at the pushing pose only, hence no shove fallback
  on_margin: 0                # Eq. 4.4.1: every point inside the hull counts
  on_min_fraction: 0          # Eq. 4.4.1 only
  on_height_margin: 0         # Eq. 4.4.1 only
  predicted_overshoot: 0      # the predicted grasp at the push length
  end_at_centroid: true       # Sec. 5.1: the path ends at centroid + length * dir
  tip_clearance: 0            # Sec. 5.1 / 5.2: fixed depths below the top
  gripper:
    opening_width: 0.07       # the thesis's gripper opens 7 cm (Sec. 1.5)
perception:
  directions_from_outline: false  # Sec. 5.1: the principal axes (PCA) of the top surface
  merge_sliver_thickness: 0   # the segmenter's segments, slivers and all
  split_color_delta: 0        # geometry only: no colour split
