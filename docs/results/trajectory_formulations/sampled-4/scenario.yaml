# Trajectory optimization (issue 12): HRP-2 in double support lowers its CoM by 10 cm in 2.2 s from
# half-sitting. The motion is NOT given: the joint B-spline, the contact forces and every limit are
# optimized together (motion.optimized, docs/scenarios.md and docs/trajectory.md). Initial guess:
# the half-sitting posture held still. The right sole is the fixed root; the left sole must stay
# within 0.1 mm of where it starts; friction cones, joint position / velocity / torque limits hold
# on every interval (exchange rounds), rest at both ends.
name: hrp2_squat_trajopt
description: HRP-2 squat (CoM -10 cm in 2.2 s), motion and forces optimized together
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
    duration: 2.2
    intervals: 11               # knot spans of the joint (degree 5) and force (degree 3) splines
    degree: 5
    initial_guess: posture
    goals:
      com_offset: [0.0, 0.0, -0.10]
      com_tolerance: 1.0e-3
    limits: {positions: true, velocities: true, torques: true}
    contact_drift: 1.0e-4
    weights: {force: 1.0, torque: 0.1, jerk: 1.0e-4}
forces:
  degree: 3
constraints:
  friction: cone
  formulation: sampled
  samples_per_interval: 4
solver:
  time_limit: 1800
  tolerance: 1.0e-6
  acceptable_tolerance: 1.0e-4
  max_iterations: 3000
output:
  rate: 1000
