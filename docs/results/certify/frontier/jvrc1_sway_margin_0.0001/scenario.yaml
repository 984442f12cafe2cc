# JVRC-1 sways its CoM sideways in double support (2 cm, 1 Hz).
name: jvrc1_sway
description: JVRC-1 sways its CoM by +-2 cm at 1 Hz in double support
robot:
  urdf: /work/wt/integ/data/robots/jvrc1/jvrc1.urdf
  posture: /work/wt/integ/data/robots/jvrc1/halfsitting.yaml
  base_pose:
    position: [0.0, 0.0, 0.8275]
    orientation: [1.0, 0.0, 0.0, 0.0]
contacts:
  file: /work/wt/integ/data/robots/jvrc1/contacts.yaml
  surfaces: [RightFoot, LeftFoot]
  root: RightFoot
  mu: 0.1081401346
motion:
  generated:
    kind: sway_com
    duration: 4.0
    com_offset: 0.02
    sway_frequency: 1.0
    sway_ramp: 1.0
    control_points: 45
forces:
  degree: 3
  control_points: 23           # 20 spans of 0.2 s, on every other motion knot (40 intervals)
solver:
  max_iterations: 500

constraints:
  margin: 0.0001
