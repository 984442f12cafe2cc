# HRP-2 sways its CoM sideways in double support (2.5 cm amplitude, 1 Hz, smooth start and stop):
# the horizontal CoM acceleration must come from friction, so the cones are really used.
name: hrp2_sway
description: HRP-2 sways its CoM by +-2.5 cm at 1 Hz in double support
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
  mu: 0.1476291417
motion:
  generated:
    kind: sway_com
    duration: 4.0
    com_offset: 0.025           # m, lateral amplitude (CoP peaks well inside the soles, docs/motion.md)
    sway_frequency: 1.0         # Hz
    sway_ramp: 1.0              # s, minimum-jerk on / off windows
    control_points: 45           # 40 spans of 0.1 s: ten per period
    posture_weights: {CHEST_JOINT0: 20, CHEST_JOINT1: 20}  # keep the chest off its -5 deg pitch limit
forces:
  degree: 3
  control_points: 23           # 20 spans of 0.2 s, on every other motion knot (40 intervals)
constraints:
  margin: 0.0003
  formulation: continuous-min
intervals:
  max_length: 0.2
solver:
  max_iterations: 500
