# The paper's first example (Sec. V, Figs. 2, 4, 6) on HRP-2: single support on the right foot
# (4 contact points, f~ of dimension 6); the robot lowers its CoM while the orientation of its
# right wrist is held constant. The motion first reaches a single-support posture (CoM over the
# right sole, left foot lifted), then lowers the CoM.
name: hrp2_single_support
description: HRP-2 on its right foot lowers its CoM by 10 cm, right wrist orientation held
robot:
  urdf: /work/wt/integ/data/robots/hrp2/hrp2.urdf
  posture: /work/wt/integ/data/robots/hrp2/halfsitting.yaml
  base_pose:
    position: [0.0, 0.0, 0.648702]
    orientation: [1.0, 0.0, 0.0, 0.0]
contacts:
  file: /work/wt/integ/data/robots/hrp2/contacts.yaml
  surfaces: [RightFoot]
  root: RightFoot
  mu: 0.002117082094
motion:
  generated:
    kind: single_support_lower_com
    duration: 2.2
    control_points: 22          # degree 5: 17 spans of 2.2/17 s, the same knots as f~ (17 intervals)
    com_offset: -0.10
    wrist_link: RARM_LINK6
    lifted_link: LLEG_LINK5
    foot_lift: 0.05
    posture_weights: {CHEST_JOINT0: 20, CHEST_JOINT1: 20}  # keep the chest off its -5 deg pitch limit
forces:
  degree: 3
  control_points: 20
constraints:
  margin: 0.0003
  formulation: continuous-min
  friction: cone
  taylor_order: 5
intervals:
  max_length: 0.2
solver:
  max_iterations: 500
