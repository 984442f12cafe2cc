# The paper's second example (Sec. V, Figs. 3, 5, 7) on HRP-2: double support, the robot lowers
# its centre of mass from half-sitting. 8 contact points (the sole corners), f~ of dimension
# 3*8 - 6 = 18 as cubic B-splines with 20 control points each (360 variables, as in the paper).
# The flagship scenario: ./scripts/flagship.sh. Format: docs/scenarios.md.
name: hrp2_double_support
description: HRP-2 lowers its CoM by 10 cm in double support from half-sitting
robot:
  urdf: /work/wt/integ/data/robots/hrp2/hrp2.urdf
  posture: /work/wt/integ/data/robots/hrp2/halfsitting.yaml
  base_pose:                    # world pose of the URDF root link (BODY) in the reference posture
    position: [0.0, 0.0, 0.648702]
    orientation: [1.0, 0.0, 0.0, 0.0]   # quaternion w, x, y, z
contacts:
  file: /work/wt/integ/data/robots/hrp2/contacts.yaml
  surfaces: [RightFoot, LeftFoot]
  root: RightFoot               # the fixed root body of the kinematics
  mu: 0.0005
motion:
  generated:
    kind: lower_com
    duration: 2.2
    control_points: 22          # degree 5: 17 spans of 2.2/17 s, the same knots as f~ (17 intervals)
    com_offset: -0.10           # m, CoM height change
    posture_weights: {CHEST_JOINT0: 20, CHEST_JOINT1: 20}  # keep the chest off its -5 deg pitch limit
forces:
  degree: 3
  control_points: 20
constraints:
  margin: 0.001
  formulation: continuous-min
  friction: cone
  taylor_order: 5
intervals:
  max_length: 0.2
solver:
  tolerance: 1.0e-8
  max_iterations: 500
  hessian: exact
output:
  rate: 1000
