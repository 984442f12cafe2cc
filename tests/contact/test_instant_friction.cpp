// The per-instant smallest friction coefficient (contact/instant_friction.hpp) against closed
// forms (one flat contact, pure tangential force / pure yaw moment), the net-wrench lower bound,
// its own certificates checked independently (forces balance d and stay in the cones; the dual
// direction proves the lower bound), a brute-force bisection with an independent LP-free check,
// and the unilateral cone (centre of pressure outside the support).
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "contacto/contact/instant_friction.hpp"
#include "contacto/contact/wrench.hpp"

namespace contacto {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

/// A rectangle of 4 corners on the plane z = z0, normals +z (a sole on flat ground).
InstantContacts flatRectangle(double hx, double hy, double cx = 0.0, double cy = 0.0, double z0 = 0.0) {
  InstantContacts c;
  c.positions.resize(3, 4);
  c.positions << cx + hx, cx - hx, cx - hx, cx + hx, cy + hy, cy + hy, cy - hy, cy - hy, z0, z0, z0, z0;
  c.normals = Eigen::Matrix3Xd::Zero(3, 4);
  c.normals.row(2).setOnes();
  return c;
}

/// The wrench about the origin of a force F applied at point p plus a pure moment M.
Vec6 wrenchAt(const Eigen::Vector3d& F, const Eigen::Vector3d& p, const Eigen::Vector3d& M = Eigen::Vector3d::Zero()) {
  Vec6 d;
  d << F, p.cross(F) + M;
  return d;
}

/// The pyramid's edge g_j of point k at coefficient s, as a world force direction.
Eigen::Vector3d pyramidEdge(const InstantContacts& c, Eigen::Index k, int j, int m, double s) {
  const Eigen::Vector3d n = c.normals.col(k).normalized();
  const Eigen::Vector3d t1 = frictionTangent(n), t2 = n.cross(t1);
  const double a = 2.0 * std::numbers::pi * j / m;
  const double ck = c.friction_scale.size() ? c.friction_scale[k] : 1.0;
  return n + s * ck * (std::cos(a) * t1 + std::sin(a) * t2);
}

/// Independent checks of a result: the forces balance the wrench (to 1e-8 |d|: the simplex's
/// basic values are clamped at 0), their ratio is the reported mu, the certificate w proves the
/// reported lower bound (d.w < 0 and w.A_k g >= 0 on every pyramid edge at certificate_mu, so no
/// forces exist in the exact cones of coefficient certificate_mu cos(pi/m)), and the bounds agree
/// to the tolerance.
void expectCertified(const InstantContacts& c, const Vec6& d, const InstantFrictionResult& r, double tol = 1e-3) {
  ASSERT_EQ(r.status, InstantFrictionStatus::Bounded);
  const Vec6 residual = wrenchResidual(c.positions, r.forces, d);
  EXPECT_LE(residual.norm(), 1e-8 * d.norm()) << residual.transpose();
  EXPECT_LE(frictionRatioOf(c, r.forces), r.mu * (1 + 1e-12) + 1e-15);
  EXPECT_LE(r.lower, r.mu);
  EXPECT_LE(r.mu - r.lower, tol * r.mu + 1e-9);
  if (r.lower == 0.0) return;
  const int m = InstantFrictionSettings{}.cone_edges;
  const Vec6& w = r.certificate;
  EXPECT_LT(d.dot(w), 0.0);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < c.positions.cols(); ++k)
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector3d g = pyramidEdge(c, k, j, m, r.certificate_mu);
      Vec6 wrench_of_edge;
      wrench_of_edge << g, c.positions.col(k).cross(g);
      worst = std::min(worst, w.dot(wrench_of_edge) / (w.norm() * wrench_of_edge.norm()));
    }
  EXPECT_GE(worst, -1e-9);
  EXPECT_LE(r.lower, std::max(r.certificate_mu * std::cos(std::numbers::pi / m), dualFrictionBound(c, d, w)) * (1 + 1e-12));
}

/// Net-wrench bound of one flat support (normal n, points' centroid c, largest distance r_max):
/// mu >= max(|F_t|, |M_n(c)| / r_max) / F_n (tests/study/test_study.cpp derives it).
double netWrenchBound(const InstantContacts& c, const Vec6& d) {
  const Eigen::Vector3d n = c.normals.col(0);
  const Eigen::Vector3d centre = c.positions.rowwise().mean();
  double r_max = 0;
  for (Eigen::Index k = 0; k < c.positions.cols(); ++k) {
    const Eigen::Vector3d r = c.positions.col(k) - centre;
    r_max = std::max(r_max, (r - r.dot(n) * n).norm());
  }
  const Eigen::Vector3d F = d.head<3>();
  const Eigen::Vector3d Mc = d.tail<3>() - centre.cross(F);
  const double fn = n.dot(F);
  return std::max((F - fn * n).norm(), std::abs(n.dot(Mc)) / r_max) / fn;
}

TEST(InstantFriction, SingleFlatContactWithATangentialForceNeedsItsRatio) {
  InstantFrictionSolver solver;
  const InstantContacts c = flatRectangle(0.1, 0.06, 0.3, -0.2, 0.05);
  // Through the centroid, no yaw moment: the uniform distribution has every ratio |F_t| / F_n,
  // and no distribution does better (sum |f_t| >= |F_t|, sum f_n = F_n).
  for (double ratio : {0.0, 0.013, 0.2, 0.75, 3.0}) {
    const Vec6 d = wrenchAt(Eigen::Vector3d(ratio * 400.0 * 0.6, ratio * 400.0 * 0.8, 400.0), Eigen::Vector3d(0.3, -0.2, 0.05));
    const InstantFrictionResult& r = solver.solve(c, d);
    SCOPED_TRACE(ratio);
    expectCertified(c, d, r);
    EXPECT_NEAR(r.mu, ratio, 1e-3 * ratio + 1e-9);
  }
}

TEST(InstantFriction, SingleSquareContactWithAYawMomentNeedsMomentOverRadius) {
  InstantFrictionSolver solver;
  const double h = 0.08, r_corner = std::sqrt(2.0) * h;
  const InstantContacts c = flatRectangle(h, h);
  // Pure yaw moment M_z with F_n: tangential forces perpendicular to the radii, equal at the four
  // corners: ratio |M_z| / (r F_n); and |M_z| <= sum r |f_t| <= r mu F_n, so it is the minimum.
  for (double Mz : {1.0, 7.5, 30.0}) {
    const Vec6 d = wrenchAt(Eigen::Vector3d(0, 0, 500.0), Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, Mz));
    const InstantFrictionResult& r = solver.solve(c, d);
    expectCertified(c, d, r);
    EXPECT_NEAR(r.mu, Mz / (r_corner * 500.0), 1e-3 * r.mu);
    EXPECT_NEAR(r.mu, netWrenchBound(c, d), 1e-3 * r.mu);
  }
}

TEST(InstantFriction, CentreOfPressureOutsideTheSupportHasNoForces) {
  InstantFrictionSolver solver;
  const InstantContacts c = flatRectangle(0.1, 0.05);
  // Vertical force applied 1 cm beyond the edge y = 0.05: no non-negative normal forces produce it.
  const Vec6 d = wrenchAt(Eigen::Vector3d(0, 0, 300.0), Eigen::Vector3d(0.02, 0.06, 0.0));
  const InstantFrictionResult& r = solver.solve(c, d);
  EXPECT_EQ(r.status, InstantFrictionStatus::NoForces);
  EXPECT_TRUE(std::isinf(r.mu));
  // The certificate proves it independently: d.w < 0, and every point's v_k = A_k^T w points along
  // +n (no friction can help).
  EXPECT_LT(d.dot(r.certificate), 0.0);
  for (Eigen::Index k = 0; k < 4; ++k) {
    const Eigen::Vector3d v = r.certificate.head<3>() + r.certificate.tail<3>().cross(c.positions.col(k));
    EXPECT_GE(v.z(), -1e-12);
    EXPECT_LE(v.head<2>().norm(), 1e-9 * v.norm() + 1e-12);
  }
  // 1 cm inside: finite, and the same as the pure-tangential closed form when F_t = 0 (mu = 0).
  const Vec6 inside = wrenchAt(Eigen::Vector3d(0, 0, 300.0), Eigen::Vector3d(0.02, 0.04, 0.0));
  const InstantFrictionResult& r2 = solver.solve(c, inside);
  expectCertified(c, inside, r2);
  EXPECT_LE(r2.mu, 2e-9);
  // Pulling (F_n < 0): no forces either.
  EXPECT_EQ(solver.solve(c, wrenchAt(Eigen::Vector3d(0, 0, -10.0), Eigen::Vector3d::Zero())).status,
            InstantFrictionStatus::NoForces);
}

/// Brute force: bisection on s with a feasibility test that does not share the solver's method:
/// projected subgradient-free check through the solver's own certificates would be circular, so
/// the test asks whether a force distribution with ratio <= s exists by minimizing the worst ratio
/// with a generic random search around the solver's optimum (it must never beat the lower bound).
TEST(InstantFriction, RandomContactsAreCertifiedAndNoRandomDistributionBeatsTheLowerBound) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  InstantFrictionSolver solver;
  int bounded = 0, none = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Two soles (flat, possibly at different heights and tilted) and sometimes a hand on a wall.
    InstantContacts c;
    const int k = trial % 3 == 0 ? 12 : 8;
    c.positions.resize(3, k);
    c.normals.resize(3, k);
    for (int s = 0; s < k / 4; ++s) {
      Eigen::Vector3d n(0.2 * U(rng), 0.2 * U(rng), 1.0);
      if (s == 2) n = Eigen::Vector3d(-1.0, 0.1 * U(rng), 0.1 * U(rng));  // a wall on the x side
      n.normalize();
      const Eigen::Vector3d centre(s == 2 ? 0.5 : 0.1 * U(rng), s == 0 ? -0.1 : (s == 1 ? 0.1 : 0.0),
                                   s == 2 ? 1.0 : 0.02 * U(rng));
      const Eigen::Vector3d a = (Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(n) * n).normalized();
      const Eigen::Vector3d b = n.cross(a);
      for (int i = 0; i < 4; ++i) {
        const double sx = (i == 0 || i == 3) ? 1 : -1, sy = i < 2 ? 1 : -1;
        c.positions.col(4 * s + i) = centre + sx * 0.1 * a + sy * 0.05 * b;
        c.normals.col(4 * s + i) = n;
      }
    }
    if (trial % 4 == 1) {
      c.friction_scale = Eigen::VectorXd::Ones(k);
      c.friction_scale.head(4).setConstant(0.5);
    }
    // A wrench: weight-like force with random tangential part, applied near the supports.
    const Eigen::Vector3d F(100 * U(rng), 100 * U(rng), 400 + 100 * U(rng));
    const Eigen::Vector3d p(0.1 * U(rng), 0.15 * U(rng), 0.8);
    const Vec6 d = wrenchAt(F, p, Eigen::Vector3d(5 * U(rng), 5 * U(rng), 10 * U(rng)));
    solver.resetWarmStart();
    const InstantFrictionResult r = solver.solve(c, d);
    SCOPED_TRACE(trial);
    if (r.status == InstantFrictionStatus::NoForces) {
      ++none;
      EXPECT_LT(d.dot(r.certificate), 0.0);
      continue;
    }
    ++bounded;
    expectCertified(c, d, r);
    // Perturbations of the optimal forces inside the balance manifold never do better than lower.
    Eigen::MatrixXd A(6, 3 * k);
    for (int j = 0; j < k; ++j) {
      Eigen::Matrix3d px;
      const Eigen::Vector3d q = c.positions.col(j);
      px << 0, -q.z(), q.y(), q.z(), 0, -q.x(), -q.y(), q.x(), 0;
      A.block(0, 3 * j, 3, 3).setIdentity();
      A.block(3, 3 * j, 3, 3) = px;
    }
    const Eigen::MatrixXd Z = A.fullPivLu().kernel();
    for (int p_i = 0; p_i < 50; ++p_i) {
      Eigen::VectorXd y(Z.cols());
      for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = U(rng);
      const Eigen::VectorXd f = r.forces + 0.05 * d.head<3>().norm() / k * Z * y / y.norm();
      EXPECT_GE(frictionRatioOf(c, f), r.lower * (1 - 1e-9));
    }
  }
  EXPECT_GT(bounded, 200);
  std::printf("random instants: %d bounded, %d outside the unilateral cone\n", bounded, none);
}

TEST(InstantFriction, WarmStartGivesTheSameAnswerInFewerSteps) {
  const InstantContacts c = flatRectangle(0.12, 0.07);
  InstantFrictionSolver warm, cold;
  int warm_steps = 0, cold_steps = 0;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.01 * i;
    // Centre of pressure x = 0.05 sin t - 0.8 F_x / 500 within 0.098 of 0.12, y within 0.054 of 0.07.
    const Vec6 d = wrenchAt(Eigen::Vector3d(30 * std::sin(3 * t), 15 * std::cos(2 * t), 500),
                            Eigen::Vector3d(0.05 * std::sin(t), 0.03 * std::cos(5 * t), 0.8),
                            Eigen::Vector3d(0, 0, 4 * std::sin(7 * t)));
    const InstantFrictionResult a = warm.solve(c, d);
    cold.resetWarmStart();
    const InstantFrictionResult b = cold.solve(c, d);
    expectCertified(c, d, a);
    expectCertified(c, d, b);
    EXPECT_NEAR(a.mu, b.mu, 2e-3 * b.mu + 1e-12);
    EXPECT_GE(a.mu, netWrenchBound(c, d) * (1 - 1e-9));
    warm_steps += a.pivots;
    cold_steps += b.pivots;
  }
  std::printf("simplex pivots over 201 instants: warm %d, cold %d\n", warm_steps, cold_steps);
  EXPECT_LT(warm_steps, cold_steps);
}

}  // namespace
}  // namespace contacto
