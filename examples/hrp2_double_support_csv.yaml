# The flagship problem with its motion read from CSV (data/motions/hrp2_lower_com.csv, sampled
# every 10 ms from the generated motion, with base columns) instead of generated: the CSV path of
# scenario files. The motion is fitted by a degree-5 B-spline with 17 knot spans (those of f~); the
# base columns must keep the root sole fixed (checked on every row).
name: hrp2_double_support_csv
description: HRP-2 double-support CoM lowering, motion from CSV
robot:
  urdf: ../data/robots/hrp2/hrp2.urdf
  posture: ../data/robots/hrp2/halfsitting.yaml
  base_pose:
    position: [0.0, 0.0, 0.648702]
    orientation: [1.0, 0.0, 0.0, 0.0]
contacts:
  file: ../data/robots/hrp2/contacts.yaml
  surfaces: [RightFoot, LeftFoot]
  root: RightFoot
  mu: 0.7
motion:
  csv:
    file: ../data/motions/hrp2_lower_com.csv
    degree: 5
    control_points: 22           # 17 spans: the same knots as f~ (17 intervals)
forces:
  degree: 3
  control_points: 20
solver:
  max_iterations: 500
