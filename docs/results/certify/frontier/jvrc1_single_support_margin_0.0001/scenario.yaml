# The paper's single-support example on JVRC-1: right foot, CoM lowered, right wrist orientation held.
name: jvrc1_single_support
description: JVRC-1 on its right foot lowers its CoM by 10 cm, right wrist orientation held
robot:
  urdf: /work/wt/integ/data/robots/jvrc1/jvrc1.urdf
  posture: /work/wt/integ/data/robots/jvrc1/halfsitting.yaml
  base_pose:
    position: [0.0, 0.0, 0.8275]
    orientation: [1.0, 0.0, 0.0, 0.0]
contacts:
  file: /work/wt/integ/data/robots/jvrc1/contacts.yaml
  surfaces: [RightFoot]
  root: RightFoot
  mu: 0.02217029123
motion:
  generated:
    kind: single_support_lower_com
    duration: 2.2
    control_points: 22          # degree 5: 17 spans of 2.2/17 s, the same knots as f~ (17 intervals)
    com_offset: -0.10
    wrist_link: r_wrist
    lifted_link: L_ANKLE_P_S
    foot_lift: 0.05
forces:
  degree: 3
  control_points: 20
intervals:
  max_length: 0.2
solver:
  max_iterations: 500

constraints:
  margin: 0.0001
