#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "contacto/core/finite.hpp"

using contacto::NumericError;
using contacto::requireFinite;

TEST(RequireFinite, AcceptsFiniteRejectsNanAndInfWithPosition) {
  EXPECT_NO_THROW(requireFinite(1.5, "x"));
  EXPECT_THROW(requireFinite(std::nan(""), "x"), NumericError);
  Eigen::Matrix2d m = Eigen::Matrix2d::Identity();
  EXPECT_NO_THROW(requireFinite(m, "m"));
  m(1, 0) = std::numeric_limits<double>::infinity();
  try {
    requireFinite(m, "coefficients");
    FAIL() << "expected NumericError";
  } catch (const NumericError& e) {
    EXPECT_NE(std::string(e.what()).find("coefficients: non-finite entry (1, 0)"), std::string::npos) << e.what();
  }
}
