// Forces of a trajectory on one interval (interval_forces.hpp): Newton-Euler coefficient by
// coefficient, the exact double evaluation (FedParametrization on the double kinematics) at the
// interval midpoint, and every Jacobian (joint control points, f~ control points, duration, and
// the torques' force Jacobian) against central differences.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/trajectory/interval_forces.hpp"
#include "testing/data.hpp"

using namespace contacto;
using contacto::testing::robotFile;

namespace {

constexpr int K = 5;
using J = Jet<K>;
constexpr double kSa = 0.31, kSb = 0.37, kT = 2.1;

struct Problem {
  Model model;
  ContactSet contacts;
  Eigen::Isometry3d root_pose;
  FixedRoot root;
  TrajectoryContacts tc;
  BSpline q, ftilde;  // normalized time
};

Problem makeProblem(const std::string& robot) {
  const bool hrp2 = robot == "hrp2";
  Model m = Model::fromUrdfFile(robotFile(robot, robot + ".urdf"));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(robot, "halfsitting.yaml"));
  ContactSetOptions o;
  o.mu = 0.7;
  o.root = "RightFoot";
  ContactSet cs = loadContactSet(robotFile(robot, "contacts.yaml"), o);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = hrp2 ? 0.648702 : 0.8275;
  const std::string foot = hrp2 ? "RLEG_LINK5" : "R_ANKLE_P_S";
  const Eigen::Isometry3d pose = linkPoseFromBase(m, m.linkIndex(foot), base, q0);
  FixedRoot root(m, foot, pose);
  TrajectoryContacts tc(m, cs, pose);
  const int n = 12;
  Eigen::MatrixXd P(m.nq(), n);
  for (int i = 0; i < m.nq(); ++i)
    for (int k = 0; k < n; ++k) P(i, k) = q0[i] + 0.2 * std::sin(0.9 * i + 1.3 * k);
  BSpline q(5, BSpline::clampedUniformKnots(5, n, 0.0, 1.0), P);
  const int D = tc.reduced_dimension, nf = 13;
  Eigen::MatrixXd F(D, nf);
  for (int d = 0; d < D; ++d)
    for (int k = 0; k < nf; ++k) F(d, k) = 40 * std::sin(0.7 * d + 0.5 * k) + (d % 3 == 2 ? 100.0 : 0.0);
  // Cubic f~ on its own uniform knots (0.3, 0.4, ...): [0.31, 0.37] lies inside one span of each spline.
  BSpline ft(3, BSpline::clampedUniformKnots(3, nf, 0.0, 1.0), F);
  return {std::move(m), std::move(cs), pose, std::move(root), std::move(tc), std::move(q), std::move(ft)};
}

struct Evaluated {
  std::unique_ptr<IntervalDerivatives<K>> kin;
  std::unique_ptr<IntervalForces<K>> forces;
};

void evaluate(const Problem& s, const BSpline& q, const BSpline& ft, double T, Evaluated& e) {
  if (!e.kin) {
    e.kin = std::make_unique<IntervalDerivatives<K>>(s.model, s.root, s.tc.points, q.degree());
    e.forces = std::make_unique<IntervalForces<K>>(s.tc, s.model.nq(), q.degree(), ft.degree());
  }
  expandWithDerivatives<K>(s.model, s.root, q, kSa, kSb, T, *e.kin);
  forcesWithDerivatives<K>(s.model, s.root, s.tc, ft, kSa, kSb, *e.kin, *e.forces);
  torquesWithDerivatives<K>(s.model, s.root, e.forces->world_matrix, *e.kin);
}

Evaluated evaluate(const Problem& s, const BSpline& q, const BSpline& ft, double T) {
  Evaluated e;
  evaluate(s, q, ft, T, e);
  return e;
}

/// Flattened values: u per point (3 (K+1)), f per point, torques.
Eigen::VectorXd flat(const Evaluated& e) {
  std::vector<J> all;
  for (const auto& u : e.forces->local)
    for (int a = 0; a < 3; ++a) all.push_back(u[a]);
  for (const auto& f : e.forces->world)
    for (int a = 0; a < 3; ++a) all.push_back(f[a]);
  for (Eigen::Index i = 0; i < e.kin->torque.size(); ++i) all.push_back(e.kin->torque[i]);
  Eigen::VectorXd v(static_cast<Eigen::Index>(all.size()) * (K + 1));
  for (std::size_t n = 0; n < all.size(); ++n)
    for (int j = 0; j <= K; ++j) v[static_cast<Eigen::Index>(n) * (K + 1) + j] = all[n][j];
  return v;
}

/// The analytic Jacobian in the same layout: block 0 = C_q, 1 = C_f, 2 = T.
Eigen::MatrixXd analytic(const Evaluated& e, int block) {
  const IntervalForces<K>& F = *e.forces;
  const int cols = block == 0 ? F.q_columns : block == 1 ? F.f_columns : 1;
  std::vector<Eigen::MatrixXd> parts;
  auto pick = [&](const Eigen::MatrixXd& q, const Eigen::MatrixXd& f, const Eigen::VectorXd& t) {
    parts.push_back(block == 0 ? q : block == 1 ? f : Eigen::MatrixXd(t));
  };
  for (std::size_t k = 0; k < F.local.size(); ++k) pick(F.local_q[k], F.local_f[k], F.local_T[k]);
  for (std::size_t k = 0; k < F.world.size(); ++k) pick(F.world_q[k], F.world_f[k], F.world_T[k]);
  pick(e.kin->torque_x, F.torque_f, e.kin->torque_T);
  Eigen::Index rows = 0;
  for (const auto& p : parts) rows += p.rows();
  Eigen::MatrixXd Jx(rows, cols);
  rows = 0;
  for (const auto& p : parts) {
    Jx.middleRows(rows, p.rows()) = p;
    rows += p.rows();
  }
  return Jx;
}

class IntervalForcesOnRobots : public ::testing::TestWithParam<std::string> {};

TEST_P(IntervalForcesOnRobots, NewtonEulerHoldsCoefficientByCoefficient) {
  const Problem s = makeProblem(GetParam());
  const Evaluated e = evaluate(s, s.q, s.ftilde, kT);
  Vector6<J> sum;
  for (int i = 0; i < 6; ++i) sum[i] = J(0.0);
  for (std::size_t k = 0; k < s.tc.points.size(); ++k) {
    const Vector3<J>& p = e.kin->points[k];
    const Vector3<J>& f = e.forces->world[k];
    const Vector3<J> m = detail::cross(p, f);
    for (int a = 0; a < 3; ++a) sum[a] += f[a], sum[3 + a] += m[a];
  }
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j <= K; ++j)
      EXPECT_NEAR(sum[i][j], e.kin->wrench[i][j], 1e-9 * (1 + std::abs(e.kin->wrench[i][j]))) << i << " " << j;
}

TEST_P(IntervalForcesOnRobots, MidpointValuesAreTheExactForces) {
  // At the midpoint (sigma = 0) the jets' constant terms are exact: compare with
  // FedParametrization::forces on the double kinematics at t = T s_mid.
  const Problem s = makeProblem(GetParam());
  const Model& m = s.model;
  const Evaluated e = evaluate(s, s.q, s.ftilde, kT);
  const double smid = 0.5 * (kSa + kSb);
  Data<double> d(m);
  const Eigen::VectorXd q = s.q.evaluate(smid), qd = s.q.evaluate(smid, 1) / kT, qdd = s.q.evaluate(smid, 2) / (kT * kT);
  const Vector6<double> df = newtonEulerWrench(m, s.root, d, q, qd, qdd);
  const int kf = s.tc.root_points, kj = s.tc.moving_points;
  Eigen::Matrix3Xd moving(3, kj);
  for (int j = 0; j < kj; ++j) moving.col(j) = pointPosition(m, d, s.tc.points[static_cast<std::size_t>(kf + j)]);
  Eigen::VectorXd f(3 * (kf + kj));
  s.tc.fed.forces(df, moving, s.ftilde.evaluate(smid), f);
  for (std::size_t k = 0; k < s.tc.points.size(); ++k) {
    const LinkInfo& link = m.links()[s.tc.points[k].link];
    const Eigen::Matrix3d A = d.rotation[link.body] * link.placement.linear() * s.tc.axes[k];
    const Eigen::Vector3d u = A.transpose() * f.segment<3>(3 * static_cast<Eigen::Index>(k));
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(e.forces->world[k][a][0], f[3 * static_cast<Eigen::Index>(k) + a], 1e-9 * (1 + f.norm())) << k;
      EXPECT_NEAR(e.forces->local[k][a][0], u[a], 1e-9 * (1 + f.norm())) << k;
    }
  }
}

TEST_P(IntervalForcesOnRobots, JacobiansMatchCentralDifferences) {
  const Problem s = makeProblem(GetParam());
  const Evaluated e = evaluate(s, s.q, s.ftilde, kT);
  const int nq = s.model.nq(), D = s.tc.reduced_dimension;
  // Joint control points (h = 1e-4: see test_interval_derivatives.cpp), every third joint.
  const Eigen::MatrixXd Aq = analytic(e, 0);
  Evaluated ws;  // reused workspace of the perturbed evaluations
  auto values = [&](const BSpline& q, const BSpline& ft, double T) {
    evaluate(s, q, ft, T, ws);
    return flat(ws);
  };
  double worst = 0.0;
  for (int k = 0; k <= s.q.degree(); ++k)
    for (int c = 0; c < nq; c += 3) {
      const double h = 1e-4;
      Eigen::MatrixXd P = s.q.controlPoints();
      BSpline qp = s.q, qm = s.q;
      P(c, e.kin->basis.first + k) += h;
      qp.setControlPoints(P);
      P(c, e.kin->basis.first + k) -= 2 * h;
      qm.setControlPoints(P);
      const Eigen::VectorXd fd = (values(qp, s.ftilde, kT) - values(qm, s.ftilde, kT)) / (2 * h);
      const Eigen::VectorXd an = Aq.col(static_cast<Eigen::Index>(k) * nq + c);
      const double scale = 1 + fd.cwiseAbs().maxCoeff();
      Eigen::Index row = 0;
      const double err = (an - fd).cwiseAbs().maxCoeff(&row);
      worst = std::max(worst, err / scale);
      ASSERT_LT(err, 3e-7 * scale) << "joint cp " << k << " joint " << c << " row " << row << ": " << an[row] << " vs "
                                   << fd[row];
    }
  std::cout << "C_q: worst relative difference " << worst << "\n";
  // f~ control points: everything is affine in them (step 1: exact up to rounding).
  const Eigen::MatrixXd Af = analytic(e, 1);
  for (int kk = 0; kk <= s.ftilde.degree(); ++kk)
    for (int d = 0; d < D; ++d) {
      Eigen::MatrixXd F = s.ftilde.controlPoints();
      BSpline fp = s.ftilde, fm = s.ftilde;
      F(d, e.forces->force_basis.first + kk) += 1.0;
      fp.setControlPoints(F);
      F(d, e.forces->force_basis.first + kk) -= 2.0;
      fm.setControlPoints(F);
      const Eigen::VectorXd fd = (values(s.q, fp, kT) - values(s.q, fm, kT)) / 2.0;
      const Eigen::VectorXd an = Af.col(static_cast<Eigen::Index>(kk) * D + d);
      EXPECT_LT((an - fd).cwiseAbs().maxCoeff(), 1e-9 * (1 + fd.cwiseAbs().maxCoeff())) << "f cp " << kk << " d " << d;
    }
  // Duration.
  const double hT = 1e-5;
  const Eigen::VectorXd fdT = (values(s.q, s.ftilde, kT + hT) - values(s.q, s.ftilde, kT - hT)) / (2 * hT);
  const Eigen::VectorXd anT = analytic(e, 2).col(0);
  EXPECT_LT((anT - fdT).cwiseAbs().maxCoeff(), 1e-6 * (1 + fdT.cwiseAbs().maxCoeff()));
  EXPECT_GT(fdT.cwiseAbs().maxCoeff(), 1.0);
}

INSTANTIATE_TEST_SUITE_P(Humanoids, IntervalForcesOnRobots, ::testing::Values("hrp2", "jvrc1"),
                         [](const auto& info) { return info.param; });

}  // namespace
