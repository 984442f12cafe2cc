# Robot-specific values of the shipped motions (data/motions/, docs/motion.md), read by
# shippedRobot("hrp2", this folder) in src/motion/shipped_motions.cpp.
urdf_root_link: BODY
base_height: 0.648702        # URDF root height at half-sitting (halfsitting.yaml header; soles at z = 0)
right_sole: RLEG_LINK5
left_sole: LLEG_LINK5
right_wrist: RARM_LINK6
# Centre of the RightFoot corners of contacts.yaml (x in [-0.1, 0.13], y in [-0.075, 0.056], z = -0.105).
right_sole_centre: [0.015, -0.0095, -0.105]
# Lateral CoM amplitude of the 1 Hz sway [m]: CoP peaks at |y| ~ 0.137 m, outer sole edges at 0.170 m.
sway_amplitude: 0.025
# The chest pitch (limit -5 deg backwards) would otherwise lean back into its limit.
posture_weights: {CHEST_JOINT0: 20.0, CHEST_JOINT1: 20.0}
