# Scaling study, 12 contact points: HRP-2 lowers its CoM by 10 cm in double support while its
# right hand rests on a table (hand surface: hrp2_contacts_hand.yaml). The generator holds every
# contact surface's link 6D, the hand included.
name: hrp2_double_support_hand
description: HRP-2 lowers its CoM by 10 cm, both feet on the ground and the right hand on a table
robot:
  urdf: ../robots/hrp2/hrp2.urdf
  posture: ../robots/hrp2/halfsitting.yaml
  base_pose:
    position: [0.0, 0.0, 0.648702]
    orientation: [1.0, 0.0, 0.0, 0.0]
contacts:
  file: hrp2_contacts_hand.yaml
  surfaces: [RightFoot, LeftFoot, RightHand]
  root: RightFoot
  mu: 0.7
motion:
  generated:
    kind: lower_com
    duration: 2.2
    com_offset: -0.10
    posture_weights: {CHEST_JOINT0: 20, CHEST_JOINT1: 20}
forces:
  degree: 3
  control_points: 20
constraints:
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
