// Trajectory layer benchmarks: the cost of one interval's expansion together with its derivatives
// with respect to the span's joint control points, by each candidate method (docs/benchmarks.md,
// "## trajectory"). Order K = 5, degree-5 joint spline (6 control points per joint act on an
// interval), root RLEG_LINK5 / R_ANKLE_P_S, 8 sole corners (4 on the root sole, 4 moving).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "contacto/model/dynamics.hpp"
#include "contacto/model/dynamics_derivatives.hpp"
#include "contacto/model/expansion.hpp"
#include "contacto/model/joint_torques.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/trajectory/dual.hpp"
#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/trajectory/interval_derivatives.hpp"
#include "contacto/trajectory/interval_forces.hpp"

namespace {

using namespace contacto;
constexpr int K = 5;
using J = Jet<K>;

std::string robotFile(const std::string& robot, const std::string& file) {
  return std::string(CONTACTO_SOURCE_DATA_DIR) + "/robots/" + robot + "/" + file;
}

struct Case {
  Model model;
  FixedRoot root;
  std::vector<LinkPoint> points;
  BSpline q;  // normalized time
  double sa = 0.3, sb = 0.38;
};

Case makeCase(const std::string& robot) {
  const bool hrp2 = robot == "hrp2";
  Model m = Model::fromUrdfFile(robotFile(robot, robot + ".urdf"));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(robot, "halfsitting.yaml"));
  const std::string right = hrp2 ? "RLEG_LINK5" : "R_ANKLE_P_S", left = hrp2 ? "LLEG_LINK5" : "L_ANKLE_P_S";
  FixedRoot root(m, right, Eigen::Isometry3d::Identity());
  std::vector<LinkPoint> pts;
  for (const std::string& foot : {right, left})
    for (double x : {-0.1, 0.13})
      for (double y : {-0.075, 0.056}) pts.push_back(m.linkPoint(foot, Eigen::Vector3d(x, y, -0.105)));
  const int n = 12;
  Eigen::MatrixXd P(m.nq(), n);
  for (int i = 0; i < m.nq(); ++i)
    for (int k = 0; k < n; ++k) P(i, k) = q0[i] + 0.1 * std::sin(0.9 * i + 1.3 * k);
  BSpline q(5, BSpline::clampedUniformKnots(5, n, 0.0, 1.0), P);
  return {std::move(m), std::move(root), std::move(pts), std::move(q)};
}

const Case& hrp2() {
  static const Case c = makeCase("hrp2");
  return c;
}
const Case& jvrc1() {
  static const Case c = makeCase("jvrc1");
  return c;
}

// ---- baseline: values only --------------------------------------------------------------------

void BM_Traj_Hrp2ExpansionValuesOnly(benchmark::State& state) {
  const Case& c = hrp2();
  DataJet<K> d(c.model);
  IntervalExpansion<K> e;
  for (auto _ : state) {
    expandOnInterval<K>(c.model, c.root, d, c.q, c.sa, c.sb, c.points, e);
    benchmark::DoNotOptimize(e.wrench.data());
  }
}
BENCHMARK(BM_Traj_Hrp2ExpansionValuesOnly);

void BM_Traj_Hrp2ExpansionValuesAndTorques(benchmark::State& state) {
  const Case& c = hrp2();
  DataJet<K> d(c.model);
  IntervalExpansion<K> e;
  Eigen::Matrix<J, Eigen::Dynamic, 1> tau(c.model.nq());
  const Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Constant(3, static_cast<Eigen::Index>(c.points.size()), 50.0);
  for (auto _ : state) {
    expandOnInterval<K>(c.model, c.root, d, c.q, c.sa, c.sb, c.points, e);
    jointTorques(c.model, c.root, d, c.points, f, tau);
    benchmark::DoNotOptimize(tau.data());
  }
}
BENCHMARK(BM_Traj_Hrp2ExpansionValuesAndTorques);

// ---- analytic: per-instant partials on jets, contracted with the basis polynomials --------------

void analyticPartials(benchmark::State& state, const Case& c) {
  DataJet<K> d(c.model);
  IntervalExpansion<K> e;
  DynamicsDerivatives<J> dd(c.model, c.root, c.points);
  for (auto _ : state) {
    expandOnInterval<K>(c.model, c.root, d, c.q, c.sa, c.sb, {}, e);
    dynamicsDerivatives(c.model, c.root, d, dd);
    benchmark::DoNotOptimize(dd.wrench_inertial_q.data());
  }
}
void BM_Traj_Hrp2AnalyticPartials(benchmark::State& state) { analyticPartials(state, hrp2()); }
void BM_Traj_Jvrc1AnalyticPartials(benchmark::State& state) { analyticPartials(state, jvrc1()); }
BENCHMARK(BM_Traj_Hrp2AnalyticPartials);
BENCHMARK(BM_Traj_Jvrc1AnalyticPartials);

void analyticControlPoints(benchmark::State& state, const Case& c, bool torques) {
  IntervalDerivatives<K> d(c.model, c.root, c.points, c.q.degree());
  Eigen::Matrix<J, 3, Eigen::Dynamic> f(3, static_cast<Eigen::Index>(c.points.size()));
  for (Eigen::Index k = 0; k < f.cols(); ++k) f.col(k) << J(5.0), J(-3.0), J(150.0);
  for (auto _ : state) {
    expandWithDerivatives<K>(c.model, c.root, c.q, c.sa, c.sb, 2.2, d);
    if (torques) torquesWithDerivatives<K>(c.model, c.root, f, d);
    benchmark::DoNotOptimize(d.wrench_x.data());
    benchmark::DoNotOptimize(d.torque_x.data());
  }
  state.counters["columns"] = d.local_columns;
}
void BM_Traj_Hrp2AnalyticControlPoints(benchmark::State& state) { analyticControlPoints(state, hrp2(), false); }
void BM_Traj_Hrp2AnalyticControlPointsWithTorques(benchmark::State& state) {
  analyticControlPoints(state, hrp2(), true);
}
void BM_Traj_Jvrc1AnalyticControlPointsWithTorques(benchmark::State& state) {
  analyticControlPoints(state, jvrc1(), true);
}
BENCHMARK(BM_Traj_Hrp2AnalyticControlPoints);
BENCHMARK(BM_Traj_Hrp2AnalyticControlPointsWithTorques);
BENCHMARK(BM_Traj_Jvrc1AnalyticControlPointsWithTorques);

// ---- forward-mode duals nested in the jets, chunked by joint ----------------------------------

/// One pass per joint with N directions: N = p + 1 seeds the control points' basis polynomials
/// (derivatives w.r.t. the control points directly); N = 3 seeds constant unit directions of
/// q_c, q'_c, q''_c (per-instant partials, still to be contracted). Values, d_f, CoM, points and
/// the torques of every pass.
template <int N>
void dualChunks(benchmark::State& state, const Case& c) {
  using D = Dual<J, N>;
  const Model& m = c.model;
  const int nq = m.nq();
  IntervalDerivatives<K> base(m, c.root, c.points, c.q.degree());
  expandWithDerivatives<K>(m, c.root, c.q, c.sa, c.sb, 1.0, base);  // for the Taylor coefficients and the basis
  const Eigen::MatrixXd& B = base.basis.coefficients;
  Data<D> dd(m);
  Eigen::Matrix<D, Eigen::Dynamic, 1> tau(nq);
  const Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Constant(3, static_cast<Eigen::Index>(c.points.size()), 50.0);
  std::vector<J> qj(nq), qdj(nq), qddj(nq);
  for (auto _ : state) {
    for (int i = 0; i < nq; ++i)
      for (int j = 0; j <= K; ++j) {
        qj[i][j] = base.taylor(i, j);
        qdj[i][j] = (j + 1) * base.taylor(i, j + 1);
        qddj[i][j] = (j + 1) * (j + 2) * base.taylor(i, j + 2);
      }
    for (int joint = 0; joint < nq; ++joint) {
      for (int i = 0; i < nq; ++i) dd.q[i] = D(qj[i]), dd.qd[i] = D(qdj[i]), dd.qdd[i] = D(qddj[i]);
      if constexpr (N == 3) {
        dd.q[joint].derivative(0) = J(1.0);
        dd.qd[joint].derivative(1) = J(1.0);
        dd.qdd[joint].derivative(2) = J(1.0);
      } else {
        for (int k = 0; k < N; ++k)
          for (int j = 0; j <= K; ++j) {
            dd.q[joint].derivative(k)[j] = B(j, k);
            dd.qd[joint].derivative(k)[j] = (j + 1) * B(j + 1, k);
            dd.qdd[joint].derivative(k)[j] = (j + 1) * (j + 2) * B(j + 2, k);
          }
      }
      detail::forwardPositions(m, c.root, dd, dd.q);
      detail::forwardVelocities(c.root, dd, dd.qd);
      detail::forwardAccelerations(c.root, dd, dd.qd, dd.qdd);
      const Vector6<D> df = newtonEulerWrench(m, dd);
      const Vector3<D> com = centerOfMass(m, dd);
      for (const LinkPoint& p : c.points) benchmark::DoNotOptimize(pointPosition(m, dd, p));
      jointTorques(m, c.root, dd, c.points, f, tau);
      benchmark::DoNotOptimize(df.data());
      benchmark::DoNotOptimize(com.data());
      benchmark::DoNotOptimize(tau.data());
    }
  }
}
void BM_Traj_Hrp2DualControlPointsChunk6(benchmark::State& state) { dualChunks<6>(state, hrp2()); }
void BM_Traj_Hrp2DualPerInstantChunk3(benchmark::State& state) { dualChunks<3>(state, hrp2()); }
BENCHMARK(BM_Traj_Hrp2DualControlPointsChunk6);
BENCHMARK(BM_Traj_Hrp2DualPerInstantChunk3);

}  // namespace

namespace {

// ---- the whole interval: kinematics, forces (f, u) and torques with every Jacobian -------------

void intervalEverything(benchmark::State& state, const std::string& robot, bool torques) {
  using namespace contacto;
  const bool hrp2 = robot == "hrp2";
  const Model m = Model::fromUrdfFile(robotFile(robot, robot + ".urdf"));
  const Eigen::VectorXd q0 = loadPosture(m, robotFile(robot, "halfsitting.yaml"));
  ContactSetOptions o;
  o.mu = 0.7;
  o.root = "RightFoot";
  const ContactSet cs = loadContactSet(robotFile(robot, "contacts.yaml"), o);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = hrp2 ? 0.648702 : 0.8275;
  const std::string foot = hrp2 ? "RLEG_LINK5" : "R_ANKLE_P_S";
  const Eigen::Isometry3d pose = linkPoseFromBase(m, m.linkIndex(foot), base, q0);
  const FixedRoot root(m, foot, pose);
  const TrajectoryContacts tc(m, cs, pose);
  Eigen::MatrixXd P(m.nq(), 16);
  for (int i = 0; i < m.nq(); ++i)
    for (int k = 0; k < 16; ++k) P(i, k) = q0[i] + 0.05 * std::sin(0.9 * i + 1.3 * k);
  const BSpline q(5, BSpline::clampedUniformKnots(5, 16, 0.0, 1.0), P);  // 11 spans
  Eigen::MatrixXd F = Eigen::MatrixXd::Constant(tc.reduced_dimension, 14, 60.0);
  const BSpline ft(3, BSpline::clampedUniformKnots(3, 14, 0.0, 1.0), F);  // 11 spans, same knots
  IntervalDerivatives<K> kin(m, root, tc.points, q.degree());
  IntervalForces<K> forces(tc, m.nq(), q.degree(), ft.degree());
  const double sa = 2.0 / 11.0, sb = 3.0 / 11.0;
  for (auto _ : state) {
    expandWithDerivatives<K>(m, root, q, sa, sb, 2.2, kin);
    forcesWithDerivatives<K>(m, root, tc, ft, sa, sb, kin, forces);
    if (torques) torquesWithDerivatives<K>(m, root, forces.world_matrix, kin);
    benchmark::DoNotOptimize(forces.local_q[0].data());
    benchmark::DoNotOptimize(kin.torque_x.data());
  }
  state.counters["q_columns"] = kin.local_columns;
  state.counters["f_columns"] = forces.f_columns;
}
void BM_Traj_Hrp2IntervalForces(benchmark::State& state) { intervalEverything(state, "hrp2", false); }
void BM_Traj_Hrp2IntervalForcesAndTorques(benchmark::State& state) { intervalEverything(state, "hrp2", true); }
void BM_Traj_Jvrc1IntervalForcesAndTorques(benchmark::State& state) { intervalEverything(state, "jvrc1", true); }
BENCHMARK(BM_Traj_Hrp2IntervalForces);
BENCHMARK(BM_Traj_Hrp2IntervalForcesAndTorques);
BENCHMARK(BM_Traj_Jvrc1IntervalForcesAndTorques);

}  // namespace
