#include "contacto/motion/min_jerk.hpp"

#include <cmath>

#include "contacto/core/error.hpp"

namespace contacto {

std::array<double, 4> minimumJerk(double u) {
  if (u <= 0.0) return {0.0, 0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0, 0.0};
  const double u2 = u * u, u3 = u2 * u;
  return {u3 * (10.0 + u * (-15.0 + 6.0 * u)),    // 10u^3 - 15u^4 + 6u^5
          u2 * (30.0 + u * (-60.0 + 30.0 * u)),   // 30u^2 - 60u^3 + 30u^4
          u * (60.0 + u * (-180.0 + 120.0 * u)),  // 60u - 180u^2 + 120u^3
          60.0 + u * (-360.0 + 360.0 * u)};       // 60 - 360u + 360u^2
}

std::array<double, 4> minimumJerkTransition(double t, double t0, double duration, double from, double to) {
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw NumericError("minimumJerkTransition: duration must be > 0, got " + std::to_string(duration));
  const auto s = minimumJerk((t - t0) / duration);
  const double d = to - from;
  return {from + d * s[0], d * s[1] / duration, d * s[2] / (duration * duration),
          d * s[3] / (duration * duration * duration)};
}

std::array<double, 4> minimumJerkWindow(double t, double T, double ramp) {
  if (!(ramp > 0.0) || !(ramp <= 0.5 * T))
    throw NumericError("minimumJerkWindow: need 0 < ramp <= T/2, got ramp " + std::to_string(ramp) + ", T " +
                       std::to_string(T));
  if (t < T - ramp) return minimumJerkTransition(t, 0.0, ramp, 0.0, 1.0);
  return minimumJerkTransition(t, T - ramp, ramp, 1.0, 0.0);
}

}  // namespace contacto
