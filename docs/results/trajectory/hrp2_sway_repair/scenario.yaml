# Trajectory optimization as repair (issue 12): the sway of examples/hrp2_sway_wide_infeasible.yaml (HRP-2
# CoM +-5 cm at 1 Hz in double support, 2 s, 0.5 s ramps) is infeasible as imposed: at the crests
# the CoP would be ~4 cm beyond the outer sole edge (`contacto diagnose examples/hrp2_sway_wide_infeasible.yaml`
# reports it, exit 3). Here the motion is optimized with the forces, as close as possible to that
# sway in w_ref int |q - q_ref|^2 (reference = the imposed sway): the nearest motion whose forces
# exist at every instant (friction cones, unilaterality, joint position / velocity / torque limits,
# the left sole held within 0.1 mm; docs/trajectory.md "Sway repair").
name: hrp2_sway_repair
description: HRP-2 +-5 cm 1 Hz sway (CoP outside the feet) repaired to the nearest feasible motion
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
    duration: 2.0
    intervals: 16               # 0.125 s knot spans: 8 per sway period
    degree: 5
    initial_guess: reference     # start from the imposed sway (the reference below)
    goals:
      com_offset: [0.0, 0.0, 0.0]   # the sway ends where it started
      com_tolerance: 5.0e-3
    limits: {positions: true, velocities: true, torques: true}
    contact_drift: 1.0e-4
    weights: {force: 0.01, torque: 0.0, jerk: 1.0e-5, reference: 1000.0}
    reference:                  # q_ref: the imposed sway (as in hrp2_sway_wide_infeasible.yaml)
      generated:
        kind: sway_com
        duration: 2.0
        com_offset: 0.05
        sway_frequency: 1.0
        sway_ramp: 0.5
        control_points: 25
        posture_weights: {CHEST_JOINT0: 20, CHEST_JOINT1: 20}
forces:
  degree: 3
constraints:
  friction: pyramid           # the inscribed pyramid (linear faces): see docs/trajectory.md "Sway repair"
solver:
  tolerance: 1.0e-6
  acceptable_tolerance: 1.0e-4
  max_iterations: 3000
  time_limit: 600               # s of CPU time (~7.5 s needed since session 7, 15 s in session 6, 119 s before; the exchange's budget is CPU time)
output:
  rate: 1000
