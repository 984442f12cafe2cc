# Infeasible on purpose (the imposed motion of hrp2_sway_repair.yaml): HRP-2 sways its CoM sideways
# by +-5 cm at 1 Hz in double support (2 s, 0.5 s minimum-jerk ramps). The linear inverted pendulum
# puts the CoP at about A (1 + z w^2 / g) ~ 4.3 A = 0.21 m from the mid-stance line at the crests,
# beyond HRP-2's outer sole edges (|y| = 0.170 m, docs/motion.md): no contact forces balance the
# motion there, whatever the friction (mu = 0.7 here). `contacto diagnose` reports it infeasible
# (exit 3); examples/hrp2_sway_repair.yaml repairs it by trajectory optimization.
name: hrp2_sway_wide_infeasible
description: HRP-2 sways its CoM by +-5 cm at 1 Hz in double support (CoP outside the feet, infeasible)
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
  generated:
    kind: sway_com
    duration: 2.0
    com_offset: 0.05            # m, lateral amplitude: the CoP leaves the support polygon
    sway_frequency: 1.0         # Hz
    sway_ramp: 0.5              # s, minimum-jerk on / off windows
    control_points: 25
    posture_weights: {CHEST_JOINT0: 20, CHEST_JOINT1: 20}
forces:
  degree: 3
  control_points: 15
constraints:
  formulation: continuous-min
solver:
  max_iterations: 300
output:
  figures: false
