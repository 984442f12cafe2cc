# Infeasible on purpose (used by the tests): a 2 s sway of the HRP-2 CoM (2.5 cm, 1 Hz) needs a
# horizontal force of up to about m * 0.025 * (2 pi)^2 ~ 1 m/s^2 * m, i.e. about 10 % of the
# weight, but with mu = 0.02 friction gives at most 2 % of the normal force: no forces exist.
# `contacto solve` reports status infeasible and exits with code 3.
# The constraints are the sampled formulation with the linear friction pyramid, so the feasible
# set is a polyhedron and IPOPT's restoration phase proves infeasibility in a few dozen
# iterations. (Infeasible at the sample times means infeasible at every instant a fortiori. With
# continuous-min and the exact cone the restoration phase stalls on this example and the run ends
# at the iteration limit instead: status iteration_limit, exit code 4.)
name: hrp2_sway_infeasible
description: a 2 s HRP-2 sway with mu = 0.02 (infeasible)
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
    duration: 2.0
    com_offset: 0.025
    sway_frequency: 1.0
    sway_ramp: 0.5
    control_points: 25
    posture_weights: {CHEST_JOINT0: 20, CHEST_JOINT1: 20}
forces:
  degree: 3
  control_points: 15
constraints:
  formulation: sampled
  samples_per_interval: 1
  friction: pyramid
solver:
  max_iterations: 300
output:
  figures: false
