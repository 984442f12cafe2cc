#include <cmath>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/motion/min_jerk.hpp"

using contacto::minimumJerk;
using contacto::minimumJerkTransition;
using contacto::minimumJerkWindow;

TEST(MinimumJerk, RestToRestBoundaryConditionsAndKnownValues) {
  for (double u : {0.0, 1.0}) {
    const auto s = minimumJerk(u);
    EXPECT_DOUBLE_EQ(s[0], u);
    EXPECT_DOUBLE_EQ(s[1], 0.0);
    EXPECT_DOUBLE_EQ(s[2], 0.0);
  }
  // Symmetry s(1-u) = 1 - s(u); peak velocity 15/8 at u = 1/2 (closed form of the quintic).
  EXPECT_NEAR(minimumJerk(0.5)[0], 0.5, 1e-15);
  EXPECT_NEAR(minimumJerk(0.5)[1], 15.0 / 8.0, 1e-14);
  EXPECT_NEAR(minimumJerk(0.5)[2], 0.0, 1e-13);
  for (double u = 0.05; u < 1.0; u += 0.1) EXPECT_NEAR(minimumJerk(1 - u)[0], 1 - minimumJerk(u)[0], 1e-14);
  // Zero jerk integral identity: integral of s''' over [0,1] = s''(1) - s''(0) = 0; jerk at ends = 60.
  EXPECT_DOUBLE_EQ(minimumJerk(1e-300)[3], 60.0);
}

TEST(MinimumJerk, DerivativesMatchFiniteDifferences) {
  const double h = 1e-6;
  for (double t = 0.13; t < 2.2; t += 0.17) {
    const auto a = minimumJerkTransition(t, 0.1, 2.0, 0.3, -0.2);
    for (int d = 0; d < 3; ++d) {
      const double fd = (minimumJerkTransition(t + h, 0.1, 2.0, 0.3, -0.2)[d] -
                         minimumJerkTransition(t - h, 0.1, 2.0, 0.3, -0.2)[d]) /
                        (2 * h);
      EXPECT_NEAR(a[d + 1], fd, 1e-6 * (1 + std::abs(fd))) << "t " << t << " derivative " << d + 1;
    }
  }
  EXPECT_DOUBLE_EQ(minimumJerkTransition(2.1, 0.1, 2.0, 0.3, -0.2)[0], -0.2);
  EXPECT_THROW(minimumJerkTransition(0.0, 0.0, 0.0, 0.0, 1.0), contacto::NumericError);
}

TEST(MinimumJerk, WindowRisesHoldsAndFallsSmoothly) {
  const double T = 4.0, ramp = 1.0;
  EXPECT_DOUBLE_EQ(minimumJerkWindow(0.0, T, ramp)[0], 0.0);
  EXPECT_DOUBLE_EQ(minimumJerkWindow(2.0, T, ramp)[0], 1.0);
  EXPECT_DOUBLE_EQ(minimumJerkWindow(T, T, ramp)[0], 0.0);
  // Continuity of value, velocity and acceleration across the ramp ends.
  for (double tj : {1.0, 3.0}) {
    const auto a = minimumJerkWindow(tj - 1e-9, T, ramp), b = minimumJerkWindow(tj + 1e-9, T, ramp);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(a[d], b[d], 1e-6);
  }
  EXPECT_THROW(minimumJerkWindow(0.0, 1.0, 0.6), contacto::NumericError);
}
