# HRP-2 soles (copied from data/robots/hrp2/contacts.yaml) plus a right-hand contact on a table,
# for the 12-point case of the scaling study (docs/results.md).
# Simplification (documented): the URDF has no hand geometry. The hand surface is a flat 6 cm x
# 6 cm patch centred 12 cm below the RARM_LINK6 origin along the link's -z (towards the fingers),
# lying on a horizontal table at the patch's height in half-sitting. Its outward normal (out of the
# hand, towards the table) is world -z at half-sitting, expressed in the RARM_LINK6 frame
# (R^T (0, 0, -1) with R the link's world rotation at half-sitting, RLEG_LINK5 at identity);
# the corners span +-3 cm along two unit axes orthogonal to it. The motion holds RARM_LINK6 6D.
LeftFoot:
  link: LLEG_LINK5
  surface_origin: [0.0, 0.0, -0.105]
  outward_normal: [0.0, 0.0, -1.0]
  corners:
    - [-0.1, -0.056, -0.105]
    - [0.13, -0.056, -0.105]
    - [0.13, 0.075, -0.105]
    - [-0.1, 0.075, -0.105]
RightFoot:
  link: RLEG_LINK5
  surface_origin: [0.0, 0.0, -0.105]
  outward_normal: [0.0, 0.0, -1.0]
  corners:
    - [-0.1, -0.075, -0.105]
    - [0.13, -0.075, -0.105]
    - [0.13, 0.056, -0.105]
    - [-0.1, 0.056, -0.105]
RightHand:
  link: RARM_LINK6
  surface_origin: [0.0, 0.0, -0.12]
  outward_normal: [-0.08213671, 0.16773102, -0.98240514]
  corners:
    - [-0.02990, 0.02916, -0.11252]
    - [0.02990, 0.02999, -0.11738]
    - [0.02990, -0.02916, -0.12748]
    - [-0.02990, -0.02999, -0.12262]
