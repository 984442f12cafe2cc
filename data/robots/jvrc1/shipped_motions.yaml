# Robot-specific values of the shipped motions (data/motions/, docs/motion.md), read by
# shippedRobot("jvrc1", this folder) in src/motion/shipped_motions.cpp.
urdf_root_link: base_link
base_height: 0.8275          # URDF root height at half-sitting (halfsitting.yaml header, mc_rtc _default_attitude)
right_sole: R_ANKLE_P_S
left_sole: L_ANKLE_P_S
right_wrist: r_wrist
# contacts.yaml RightFoot surface_origin = centre of its corners.
right_sole_centre: [0.030310330912470818, -0.001216750591993332, -0.10773589462041855]
# Higher CoM and narrower soles than HRP-2: CoP peaks at |y| ~ 0.116 m (edges at 0.144 / 0.149 m).
sway_amplitude: 0.02
posture_weights: {}
