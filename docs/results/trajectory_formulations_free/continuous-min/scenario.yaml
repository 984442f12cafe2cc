# Trajectory optimization with the duration free (issue 12): the HRP-2 squat of
# hrp2_squat_trajopt.yaml (CoM -10 cm from half-sitting, double support, the right sole the fixed
# root, the left sole held within 0.1 mm), with T a variable in [0.5, 3] s and the cost w_T T added
# (weights.duration): the optimizer shortens the motion until a limit stops it. At the optimum a
# joint velocity or torque limit is active (report.json dense_check max_velocity_limit_ratio /
# max_torque_limit_ratio >= 0.99): the proof that those constraints are real.
name: hrp2_fast_squat_trajopt
description: HRP-2 squat (CoM -10 cm) as fast as the limits allow, duration optimized
robot:
  urdf: /work/wt/integ/data/robots/hrp2/hrp2.urdf
  posture: /work/wt/integ/data/robots/hrp2/halfsitting.yaml
  base_pose:
    position: [0.0, 0.0, 0.648702]
    orientation: [1.0, 0.0, 0.0, 0.0]
contacts:
  file: /work/wt/integ/data/robots/hrp2/contacts.yaml
  surfaces: [RightFoot, LeftFoot]
  root: RightFoot
  mu: 0.7
motion:
  optimized:
    duration: {initial: 2.2, min: 0.2, max: 3.0}
    intervals: 11
    degree: 5
    initial_guess: posture
    goals:
      com_offset: [0.0, 0.0, -0.10]
      com_tolerance: 1.0e-3
    limits: {positions: true, velocities: true, torques: true, torque_scale: 0.9}
    contact_drift: 1.0e-4
    weights: {force: 1.0, torque: 0.1, jerk: 1.0e-4, duration: 100.0}
forces:
  degree: 3
constraints:
  friction: cone
  formulation: continuous-min
  samples_per_interval: 1
solver:
  time_limit: 1800
  tolerance: 1.0e-6
  acceptable_tolerance: 1.0e-4
  max_iterations: 3000
output:
  rate: 1000
