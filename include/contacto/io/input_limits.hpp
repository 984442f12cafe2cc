#pragma once
// Bounds on every size and number a scenario (or the command line) can ask for. Beyond them a run
// would exhaust memory or time, or overflow (mu = 1e308 squared is inf) instead of failing with a
// message; each bound is far beyond what a humanoid scenario needs (docs/reliability.md).
#include <cstddef>

namespace contacto::io {

inline constexpr double kMaxMotionDuration = 600.0;  ///< [s] one scenario's motion (10 minutes)
inline constexpr double kMinFriction = 1e-6;         ///< friction coefficient, lower bound
inline constexpr double kMaxFriction = 1e3;          ///< friction coefficient, upper bound
inline constexpr double kMinScale = 1e-3;            ///< contacts.scale
inline constexpr double kMaxScale = 1e3;
inline constexpr double kMaxBaseDistance = 1e3;      ///< [m] robot.base_pose.position from the origin
inline constexpr double kMaxRate = 1e5;              ///< [Hz] output.rate
inline constexpr double kMaxOutputSamples = 2e7;     ///< output.rate x duration
inline constexpr int kMaxKeyframes = 20000;          ///< motion.generated: duration / keyframe_step
inline constexpr int kMaxMotionControlPoints = 20000;
inline constexpr int kMaxForceControlPoints = 5000;
inline constexpr int kMaxIntervals = 20000;          ///< duration / intervals.max_length, boundaries
inline constexpr int kMaxSamplesPerInterval = 1000;
inline constexpr double kMaxSolverTime = 1e6;        ///< [s] solver.time_limit

}  // namespace contacto::io
