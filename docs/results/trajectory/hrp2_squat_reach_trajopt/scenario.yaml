# Trajectory optimization with tracking terms (issue 12, motion.optimized.goals.poses and the
# reference cost): the HRP-2 squat of hrp2_squat_trajopt.yaml (CoM -10 cm in 2.2 s, both soles,
# motion and forces optimized together) that also brings a point 10 cm below the left wrist 10 cm
# forward and 5 cm up by the end (a pose goal within 2 mm per axis), while a small reference cost
# w_ref int |q - q_posture|^2 keeps the rest of the body near half-sitting.
name: hrp2_squat_reach_trajopt
description: HRP-2 squat (CoM -10 cm in 2.2 s) reaching 10 cm forward with the left hand, motion and forces optimized together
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
  optimized:
    duration: 2.2
    intervals: 11               # knot spans of the joint (degree 5) and force (degree 3) splines
    degree: 5
    initial_guess: posture
    goals:
      com_offset: [0.0, 0.0, -0.10]
      com_tolerance: 1.0e-3
      poses:
        - {link: LARM_LINK6, point: [0.0, 0.0, -0.1], time: 2.2, offset: [0.10, 0.0, 0.05], position_tolerance: 2.0e-3}
    limits: {positions: true, velocities: true, torques: true}
    contact_drift: 1.0e-4
    weights: {force: 1.0, torque: 0.1, jerk: 1.0e-4, reference: 0.01}
    reference: posture
forces:
  degree: 3
constraints:
  friction: cone
solver:
  tolerance: 1.0e-6
  acceptable_tolerance: 1.0e-4
  max_iterations: 3000
output:
  rate: 1000
