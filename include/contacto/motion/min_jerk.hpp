#pragma once
// Minimum-jerk profiles: the smooth task trajectories the keyframe IK follows. The quintic
// s(u) = 10u^3 - 15u^4 + 6u^5 minimizes the integral of the squared jerk between two rest states
// (Flash & Hogan); it starts and stops with zero velocity and acceleration, so a CoM following it
// needs no force jump at either end.
#include <array>

namespace contacto {

/// s(u) and its first three derivatives w.r.t. u for u in [0, 1]; u is clamped to [0, 1]
/// (s = 0 before, s = 1 after, derivatives zero outside).
std::array<double, 4> minimumJerk(double u);

/// Value and first three time derivatives of a minimum-jerk transition from `from` (at t0) to `to`
/// (at t0 + duration). Requires duration > 0 (NumericError otherwise).
std::array<double, 4> minimumJerkTransition(double t, double t0, double duration, double from, double to);

/// A smooth on/off window on [0, T]: rises from 0 to 1 by minimum jerk on [0, ramp], stays at 1,
/// falls back to 0 on [T - ramp, T]. Used to start and stop the sway motion at rest.
/// Requires 0 < ramp <= T / 2. Returns value and first three time derivatives.
std::array<double, 4> minimumJerkWindow(double t, double T, double ramp);

}  // namespace contacto
