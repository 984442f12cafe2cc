#include <limits>

#include <gtest/gtest.h>

#include "contacto/core/finite.hpp"
#include "contacto/taylor/jet.hpp"

TEST(RequireFiniteOnJets, RejectsANonFiniteHigherCoefficient) {
  Eigen::Matrix<contacto::Jet<3>, 2, 1> v;
  v(0) = contacto::Jet<3>::variable(1.0);
  v(1) = contacto::Jet<3>(2.0);
  EXPECT_NO_THROW(contacto::requireFinite(v, "jets"));
  v(1)[2] = std::numeric_limits<double>::quiet_NaN();  // c_0 finite, c_2 not: still rejected
  EXPECT_THROW(contacto::requireFinite(v, "jets"), contacto::NumericError);
}
