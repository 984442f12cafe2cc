#pragma once
/// \file
/// The trajectory problem's start from the tracking reference (motion.optimized.initial_guess:
/// reference): a repair starts from the motion it repairs instead of the posture held still.
#include <Eigen/Core>

namespace contacto {

struct TrajectorySetup;

/// Joint control points (nq x joint_control_points) of the start: P_i = q_ref(g_i) at the Greville
/// abscissae g_i = (u_{i+1} + ... + u_{i+p}) / p of the joint knots (the B-spline quasi-interpolant:
/// exact for straight lines, O(h^2) otherwise), with the boundary conditions of the problem held
/// exactly: P_0 = P_1 = P_2 = q0 (fixed, start at rest) and P_{n-3} = P_{n-2} = P_{n-1} = q_ref(1)
/// (rest at the end). InputError when the setup has no reference motion.
Eigen::MatrixXd referenceControlPoints(const TrajectorySetup& setup);

}  // namespace contacto
