# The paper's double-support example on JVRC-1 (a public humanoid of HRP-2's family).
name: jvrc1_double_support
description: JVRC-1 lowers its CoM by 10 cm in double support from half-sitting
robot:
  urdf: /work/wt/integ/data/robots/jvrc1/jvrc1.urdf
  posture: /work/wt/integ/data/robots/jvrc1/halfsitting.yaml
  base_pose:                    # URDF root link base_link (= PELVIS_S) in half-sitting (mc_rtc)
    position: [0.0, 0.0, 0.8275]
    orientation: [1.0, 0.0, 0.0, 0.0]
contacts:
  file: /work/wt/integ/data/robots/jvrc1/contacts.yaml
  surfaces: [RightFoot, LeftFoot]
  root: RightFoot
  mu: 0.0137040468
motion:
  generated:
    kind: lower_com
    duration: 2.2
    control_points: 22          # degree 5: 17 spans of 2.2/17 s, the same knots as f~ (17 intervals)
    com_offset: -0.10
forces:
  degree: 3
  control_points: 20
constraints:
  margin: 0.0003
  formulation: continuous-min
intervals:
  max_length: 0.2
solver:
  max_iterations: 500
