// Friction functions: closed-form cone geometry, gradients / Hessians vs. central differences.
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "contacto/contact/contact_surface.hpp"
#include "contacto/contact/friction.hpp"
#include "testing/finite_difference.hpp"

using namespace contacto;

namespace {

PointFrame randomFrame(std::mt19937& rng) {
  std::normal_distribution<double> g;
  const Eigen::Vector3d out(g(rng), g(rng), g(rng));
  const Eigen::Matrix3d R = surfaceAxesFromOutwardNormal(out);
  return {R.col(2), R.col(0), R.col(1)};
}

Eigen::Vector3d inFrame(const PointFrame& fr, double a, double b, double c) {
  return a * fr.tangent1 + b * fr.tangent2 + c * fr.normal;
}

}  // namespace

TEST(Friction, ConeValuesMatchTheAngleToTheNormal) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const PointFrame fr = randomFrame(rng);
    const double mu = 0.2 + u(rng);
    const double theta = 1.5 * u(rng);  // angle from the inward normal
    const double phi = 6.28 * u(rng);
    const double mag = 1.0 + 500.0 * u(rng);
    const Eigen::Vector3d f =
        inFrame(fr, mag * std::sin(theta) * std::cos(phi), mag * std::sin(theta) * std::sin(phi), mag * std::cos(theta));
    // g_c = |f|^2 (mu^2 cos^2 - sin^2); margin = |f| (mu cos - sin); ratio = tan(theta) / mu
    const double c = std::cos(theta), s = std::sin(theta);
    EXPECT_NEAR(coneFunction(mu, fr.normal, f), mag * mag * (mu * mu * c * c - s * s), 1e-10 * mag * mag);
    EXPECT_NEAR(normalFunction(fr.normal, f), mag * c, 1e-12 * mag);
    EXPECT_NEAR(coneMargin(mu, fr.normal, f), mag * (mu * c - s), 1e-12 * mag);
    EXPECT_NEAR(coneRatio(mu, fr.normal, f), std::tan(theta) / mu, 1e-11 * (1 + std::tan(theta) / mu));
  }
  // below the ground: ratio infinite, margin negative
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(std::isinf(coneRatio(0.5, n, Eigen::Vector3d(0.1, 0, -1))));
  EXPECT_LT(coneMargin(0.5, n, Eigen::Vector3d(0.1, 0, -1)), 0.0);
  // on the boundary: zero
  EXPECT_NEAR(coneFunction(0.5, n, Eigen::Vector3d(0.3, 0.4, 1.0)), 0.0, 1e-15);
  EXPECT_NEAR(coneRatio(0.5, n, Eigen::Vector3d(0.3, 0.4, 1.0)), 1.0, 1e-15);
}

TEST(Friction, PyramidCircumscribesTheConeAndItsInscribedVariantIsInside) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const PointFrame fr = randomFrame(rng);
  const double mu = 0.6;
  // an edge of the pyramid (|t1.f| = |t2.f| = mu f_n) is outside the cone by sqrt(2)
  const Eigen::Vector3d edge = inFrame(fr, mu, mu, 1.0);
  const Eigen::Vector4d ge = pyramidFunctions(mu, fr, edge);
  EXPECT_NEAR(ge.minCoeff(), 0.0, 1e-14);
  EXPECT_NEAR(coneRatio(mu, fr.normal, edge), std::sqrt(2.0), 1e-14);
  int inPyramid = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d f = inFrame(fr, u(rng), u(rng), 0.5 + 0.5 * u(rng));
    const Eigen::Vector4d gi = pyramidFunctions(inscribedPyramidMu(mu), fr, f);
    if (gi.minCoeff() >= 0.0) {
      ++inPyramid;
      EXPECT_LE(coneRatio(mu, fr.normal, f), 1.0 + 1e-12);
    }
    // inside the cone => inside the circumscribing pyramid
    if (coneFunction(mu, fr.normal, f) >= 0.0 && normalFunction(fr.normal, f) >= 0.0) {
      EXPECT_GE(pyramidFunctions(mu, fr, f).minCoeff(), -1e-12);
    }
  }
  EXPECT_GT(inPyramid, 50);
}

TEST(Friction, GradientsAndHessiansMatchFiniteDifferences) {
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 50.0);
  for (int trial = 0; trial < 20; ++trial) {
    const PointFrame fr = randomFrame(rng);
    const double mu = 0.3 + 0.01 * trial;
    const Eigen::Vector3d f(g(rng), g(rng), g(rng));
    using contacto::testing::centralJacobian;
    const auto cone = [&](const Eigen::VectorXd& x) {
      return Eigen::VectorXd::Constant(1, coneFunction(mu, fr.normal, Eigen::Vector3d(x)));
    };
    const auto coneGrad = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(coneGradient(mu, fr.normal, Eigen::Vector3d(x))); };
    const auto normal = [&](const Eigen::VectorXd& x) {
      return Eigen::VectorXd::Constant(1, normalFunction(fr.normal, Eigen::Vector3d(x)));
    };
    const auto pyr = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(pyramidFunctions(mu, fr, Eigen::Vector3d(x))); };
    const double scale = f.squaredNorm();
    EXPECT_LE((centralJacobian(cone, f, 1e-3).transpose() - coneGradient(mu, fr.normal, f)).norm(), 1e-8 * scale);
    EXPECT_LE((centralJacobian(coneGrad, f, 1e-3) - coneHessian(mu, fr.normal)).norm(), 1e-9);
    EXPECT_LE((centralJacobian(normal, f, 1e-3).transpose() - normalGradient(fr.normal)).norm(), 1e-9);
    EXPECT_LE((centralJacobian(pyr, f, 1e-3) - pyramidGradient(mu, fr)).norm(), 1e-9);
    // quadratic: g(f + h) = g(f) + grad.h + h^T H h / 2 exactly
    const Eigen::Vector3d h(g(rng), g(rng), g(rng));
    EXPECT_NEAR(coneFunction(mu, fr.normal, Eigen::Vector3d(f + h)),
                coneFunction(mu, fr.normal, f) + coneGradient(mu, fr.normal, f).dot(h) +
                    0.5 * h.dot(coneHessian(mu, fr.normal) * h),
                1e-10 * (scale + h.squaredNorm()));
  }
}

TEST(Friction, PointFrameRotatesTheSurfaceAxesWithTheLink) {
  const ContactSurface s = makeContactSurface("S", "L", 0.5, Eigen::Matrix3Xd::Zero(3, 1), Eigen::Vector3d(0, 0, -1),
                                              Eigen::Vector3d::Zero());
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const PointFrame fr = pointFrame(s, R);
  EXPECT_TRUE(fr.normal.isApprox(R * Eigen::Vector3d::UnitZ(), 1e-15));  // inward = -outward, rotated
  EXPECT_TRUE(fr.tangent1.isApprox(R.col(0), 1e-15));
  EXPECT_TRUE(fr.tangent2.isApprox(R.col(1), 1e-15));
}
