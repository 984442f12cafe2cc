# Infeasible on purpose (used by the tests): the sway needs a horizontal force of about
# m * 0.03 * (2 pi)^2 = 1.2 m/s^2 * m, i.e. about 12 % of the weight, but with mu = 0.02 the
# friction cones allow at most 2 % of the normal force. `contacto solve` exits with code 3.
name: hrp2_sway_infeasible
description: the HRP-2 sway with mu = 0.02 (infeasible)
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
  mu: 0.02
motion:
  generated:
    kind: sway_com
    duration: 4.0
    com_offset: 0.03
    sway_frequency: 1.0
    sway_ramp: 1.0
    control_points: 25
forces:
  degree: 3
  control_points: 30
solver:
  max_iterations: 300
output:
  figures: false
