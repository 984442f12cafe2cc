// Sec. II two-link example: derivatives against finite differences, and the three outcomes
// checked densely (exact trigonometry, independent of the Taylor models the constraints use).
#include <cmath>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/nlp/derivative_check.hpp"
#include "contacto/study/two_link_arm.hpp"

namespace contacto::study {
namespace {

// A non-constant, non-symmetric iterate near the start.
Eigen::VectorXd wiggle(const nlp::Problem& p) {
  Eigen::VectorXd x = p.initialValues();
  for (Eigen::Index i = 1; i < x.size(); ++i) x[i] += 0.05 * std::sin(1.7 * i) + 0.01 * i;
  return x;
}

TEST(TwoLinkArm, DerivativesMatchFiniteDifferences) {
  for (TwoLinkVariant v : {TwoLinkVariant::BothJointsTaylorEquality, TwoLinkVariant::BothJointsBand,
                           TwoLinkVariant::Eliminated}) {
    TwoLinkSettings s;
    s.variant = v;
    s.band = 1e-3;
    nlp::Problem p;
    buildTwoLinkProblem(s, p);
    const Eigen::VectorXd x = wiggle(p);
    const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(p.numConstraints(), 0.3, 1.1);
    const nlp::DerivativeCheckResult r = nlp::checkDerivatives(p, x, lambda);
    SCOPED_TRACE(toString(v));
    EXPECT_LT(r.gradient.max_abs, 1e-6);
    EXPECT_LT(r.jacobian.max_abs, 1e-6);
    EXPECT_TRUE(r.hessian_checked);
    EXPECT_LT(r.hessian.max_abs, 1e-5);
  }
}

}  // namespace
}  // namespace contacto::study
