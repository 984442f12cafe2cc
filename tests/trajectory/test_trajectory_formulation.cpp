// The trajectory problem's fixed-row formulations (trajectory_formulation.hpp): sampled and hull.
// Checked against: central differences (every row kind's Jacobian), the margins evaluated
// independently (the family's own rows at the sample points; the cone from the jets' values, not
// from the product's coefficients), the Bernstein end-point identity (beta_0 = g(-h), beta_n = g(h))
// and the convex-hull property (min beta <= the dense minimum of the margin polynomial).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/core/error.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/nlp/derivative_check.hpp"
#include "contacto/trajectory/trajectory_formulation.hpp"
#include "contacto/trajectory/trajectory_problem.hpp"
#include "testing/data.hpp"
#include "testing/standing_robot.hpp"

using namespace contacto;

namespace {

constexpr int K = kTrajectoryOrder;

// HRP-2 standing in half-sitting (tests/testing/standing_robot.hpp).
struct Hrp2 : contacto::testing::StandingRobot {
  Hrp2() : StandingRobot("hrp2") {}
};

TrajectorySettings squat(ConstraintFormulation f, int intervals) {
  TrajectorySettings s;
  s.duration = 2.2;
  s.com_offset = Eigen::Vector3d(0, 0, -0.10);
  s.weight_torque = 0.1;
  s.intervals = intervals;
  s.formulation = f;
  s.samples_per_interval = 4;
  return s;
}


bool isCone(const TrajectoryFamily& f, const TrajectoryFamily::Slot& s) {
  return f.kind() == TrajectoryFamilyKind::Friction && static_cast<FrictionFunction>(s.function) == FrictionFunction::Cone;
}

/// The cone margin (mu^2 u_n^2 - |u_t|^2) / W^2 from the jets' VALUES at tau (independent of the
/// rows' coefficient convolution).
double coneAt(const TrajectoryEvaluation& e, const TrajectoryFamily::Slot& s, double tau) {
  const auto p = static_cast<std::size_t>(s.item);
  const auto& u = e.forces(s.interval).local[p];
  const double mu = e.setup().contacts.mu[p], W = e.setup().force_scale;
  const double u1 = u[0].eval(tau), u2 = u[1].eval(tau), un = u[2].eval(tau);
  return (mu * mu * un * un - u1 * u1 - u2 * u2) / (W * W);
}

/// The slot's margin at tau, independently of the formulation rows: the family's own row for the
/// linear functions (a cut there), coneAt for the cone.
double marginAt(const TrajectoryEvaluation& e, const TrajectoryFamily& f, const TrajectoryFamily::Slot& s, double tau) {
  if (isCone(f, s)) return coneAt(e, s, tau);
  double v = 0.0;
  f.rowValue(s, sip::Cut{tau}, v);
  return v;
}

}  // namespace

TEST(TrajectoryFormulation, FirstDerivativesOfEveryRowKindMatchCentralDifferences) {
  const Hrp2 hrp2;
  for (ConstraintFormulation form : {ConstraintFormulation::Sampled, ConstraintFormulation::Hull}) {
    TrajectorySettings s = squat(form, 2);
    const auto setup = hrp2.setup(s);
    TrajectoryEvaluation e(setup);
    const auto families = makeTrajectoryFamilies(e);
    ASSERT_EQ(families.size(), 5u);
    const Eigen::VectorXd x = contacto::testing::perturbedStart(e);
    for (const auto& family : families) {
      TrajectorySubproblem sub(e, {family.get()});
      nlp::Problem& problem = sub.assemble(sip::CutSet{}, x);
      const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(problem.numConstraints());
      const nlp::DerivativeCheckResult r = nlp::checkDerivatives(problem, x, lambda, 1.0, 1e-6);
      std::printf("%s %s: rows %ld, jacobian max abs %.3g rel %.3g\n", toString(form).c_str(),
                  std::string(family->name()).c_str(), static_cast<long>(problem.numConstraints()), r.jacobian.max_abs,
                  r.jacobian.max_rel);
      EXPECT_LT(r.jacobian.max_rel, 1e-5) << toString(form) << " " << family->name();
    }
  }
}

TEST(TrajectoryFormulation, SampledRowsAreTheMarginsAtTheSamplesAndHullRowsBoundThemBelow) {
  const Hrp2 hrp2;
  for (ConstraintFormulation form : {ConstraintFormulation::Sampled, ConstraintFormulation::Hull}) {
    const auto setup = hrp2.setup(squat(form, 3));
    TrajectoryEvaluation e(setup);
    const auto families = makeTrajectoryFamilies(e);
    const Eigen::VectorXd x = contacto::testing::perturbedStart(e);
    for (const auto& family : families) {
      TrajectorySubproblem sub(e, {family.get()});
      nlp::Problem& problem = sub.assemble(sip::CutSet{}, x);
      problem.setVariables(x);
      const nlp::VariableBlock block = problem.constraintBlock("formulation_rows");
      Eigen::VectorXd g(problem.numConstraints());
      problem.constraints(g);
      Eigen::Index row = block.offset;
      double worstSample = 0.0, worstEnd = 0.0, worstHull = -1e300;
      int sampledRows = 0, hullConservative = 0;
      for (const TrajectoryFamily::Slot& slot : family->slots()) {
        const double h = family->halfWidth(static_cast<std::size_t>(&slot - family->slots().data()));
        const double scale = 1.0 + std::abs(marginAt(e, *family, slot, 0.0));
        if (form == ConstraintFormulation::Sampled) {
          const int S = setup->settings.samples_per_interval;
          for (int r = 0; r < S; ++r, ++row, ++sampledRows) {
            const double tau = -h + 2.0 * h * r / (S - 1);
            worstSample = std::max(worstSample, std::abs(g[row] - marginAt(e, *family, slot, tau)) / scale);
          }
        } else {
          const int n = isCone(*family, slot) ? 2 * K + 1 : K + 1;
          const Eigen::VectorXd beta = g.segment(row, n);
          row += n;
          // Bernstein end points are the polynomial's end values.
          worstEnd = std::max(worstEnd, std::abs(beta[0] - marginAt(e, *family, slot, -h)) / scale);
          worstEnd = std::max(worstEnd, std::abs(beta[n - 1] - marginAt(e, *family, slot, h)) / scale);
          // Convex hull: min beta <= min over a dense sampling of the polynomial.
          double dense = 1e300;
          for (int j = 0; j <= 400; ++j) dense = std::min(dense, marginAt(e, *family, slot, -h + 2.0 * h * j / 400));
          worstHull = std::max(worstHull, (beta.minCoeff() - dense) / scale);
          if (beta.minCoeff() < dense - 1e-9 * scale) ++hullConservative;
        }
      }
      EXPECT_EQ(row, block.offset + block.size) << family->name();
      if (form == ConstraintFormulation::Sampled) {
        EXPECT_EQ(sampledRows, block.size);
        EXPECT_LT(worstSample, 1e-10) << family->name();
      } else {
        std::printf("hull %s: end-point error %.3g, max (min beta - dense min) %.3g, %d slots strictly conservative\n",
                    std::string(family->name()).c_str(), worstEnd, worstHull, hullConservative);
        EXPECT_LT(worstEnd, 1e-9) << family->name();
        EXPECT_LT(worstHull, 1e-9) << family->name();
        EXPECT_GT(hullConservative, 0) << family->name();  // a perturbed point: not every margin is monotone
      }
    }
  }
}

// The cone rows' Hessian in the f~ block (exact: the rows are quadratic in C_f) against central
// differences of the analytic Jacobian, with the cost switched off (objective factor 0) and
// multipliers of both signs.
TEST(TrajectoryFormulation, ConeHessianInTheForceBlockMatchesDifferencesOfTheJacobian) {
  const Hrp2 hrp2;
  for (ConstraintFormulation form : {ConstraintFormulation::Sampled, ConstraintFormulation::Hull}) {
    const auto setup = hrp2.setup(squat(form, 2));
    TrajectoryEvaluation e(setup);
    const auto families = makeTrajectoryFamilies(e);
    ASSERT_EQ(families[0]->kind(), TrajectoryFamilyKind::Friction);
    const Eigen::VectorXd x = contacto::testing::perturbedStart(e);
    TrajectorySubproblem sub(e, {families[0].get()});
    nlp::Problem& problem = sub.assemble(sip::CutSet{}, x);
    const Eigen::Index m = problem.numConstraints(), n = problem.numVariables();
    Eigen::VectorXd lambda(m);
    for (Eigen::Index r = 0; r < m; ++r) lambda[r] = std::cos(0.9 * static_cast<double>(r));
    const auto& js = problem.jacobianStructure();
    auto jacobian = [&](const Eigen::VectorXd& at) {
      problem.setVariables(at);
      Eigen::VectorXd v(static_cast<Eigen::Index>(js.size()));
      problem.jacobianValues(v);
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n);
      for (std::size_t k = 0; k < js.size(); ++k) J(js[k].row, js[k].col) += v[static_cast<Eigen::Index>(k)];
      return J;
    };
    problem.setVariables(x);
    const auto& hs = problem.hessianStructure();
    Eigen::VectorXd hv(static_cast<Eigen::Index>(hs.size()));
    problem.hessianValues(0.0, lambda, hv);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t k = 0; k < hs.size(); ++k) H(hs[k].row, hs[k].col) += hv[static_cast<Eigen::Index>(k)];
    const Eigen::Index f0 = setup->jointVariables();
    double worst = 0.0, scale = 0.0;
    const double step = 1e-4;
    for (Eigen::Index c = f0; c < n; ++c) {
      Eigen::VectorXd xp = x, xm = x;
      xp[c] += step;
      xm[c] -= step;
      const Eigen::VectorXd col = (jacobian(xp) - jacobian(xm)).transpose() * lambda / (2.0 * step);
      for (Eigen::Index r = c; r < n; ++r) {
        worst = std::max(worst, std::abs(col[r] - H(r, c)));
        scale = std::max(scale, std::abs(col[r]));
      }
    }
    std::printf("%s cone Hessian (f~ block): max abs error %.3g, max entry %.3g\n", toString(form).c_str(), worst, scale);
    EXPECT_GT(scale, 1e-3);
    EXPECT_LT(worst, 1e-6 * scale);
  }
}

// A free duration (the variable T): the T column of every row kind of both formulations against
// central differences of the rows in T (drift and joint positions: no T entry, no dependence),
// then the whole NLP in every column. Velocity limits at 0.05 of the URDF's so that their rows
// matter; T = 1.7 in [0.5, 4].
TEST(TrajectoryFormulation, FreeDurationRowsHaveTheirExactDurationColumn) {
  const Hrp2 hrp2;
  for (ConstraintFormulation form : {ConstraintFormulation::Sampled, ConstraintFormulation::Hull}) {
    TrajectorySettings s = squat(form, 2);
    s.duration = 1.9;
    s.duration_free = true;
    s.duration_min = 0.5;
    s.duration_max = 4.0;
    s.weight_duration = 0.3;
    s.limits.velocity_scale = 0.05;
    const auto setup = hrp2.setup(s);
    TrajectoryEvaluation e(setup);
    const auto families = makeTrajectoryFamilies(e);
    ASSERT_EQ(families.size(), 5u);
    Eigen::VectorXd x = contacto::testing::perturbedStart(e);
    const Eigen::Index t = x.size() - 1;
    ASSERT_EQ(t, setup->jointVariables() + setup->forceVariables());
    x[t] = 1.7;
    for (const auto& family : families) {
      TrajectorySubproblem sub(e, {family.get()});
      nlp::Problem& problem = sub.assemble(sip::CutSet{}, x);
      const nlp::VariableBlock block = problem.constraintBlock("formulation_rows");
      const auto& js = problem.jacobianStructure();
      problem.setVariables(x);
      Eigen::VectorXd v(static_cast<Eigen::Index>(js.size()));
      problem.jacobianValues(v);
      Eigen::VectorXd column = Eigen::VectorXd::Zero(block.size);
      int entries = 0;
      for (std::size_t k = 0; k < js.size(); ++k)
        if (js[k].col == t && js[k].row >= block.offset && js[k].row < block.offset + block.size) {
          column[js[k].row - block.offset] += v[static_cast<Eigen::Index>(k)];
          ++entries;
        }
      const double step = 1e-6;
      Eigen::VectorXd xp = x, xm = x, gp(problem.numConstraints()), gm(problem.numConstraints());
      xp[t] += step;
      xm[t] -= step;
      problem.setVariables(xp);
      problem.constraints(gp);
      problem.setVariables(xm);
      problem.constraints(gm);
      const Eigen::VectorXd fd = (gp - gm).segment(block.offset, block.size) / (2.0 * step);
      double worst = 0.0;
      for (Eigen::Index r = 0; r < block.size; ++r)
        worst = std::max(worst, std::abs(fd[r] - column[r]) / std::max(1.0, std::abs(fd[r])));
      std::printf("%s %s: %ld rows, %d T entries, d row / dT max %.3g, error %.3g\n", toString(form).c_str(),
                  std::string(family->name()).c_str(), static_cast<long>(block.size), entries, fd.cwiseAbs().maxCoeff(),
                  worst);
      EXPECT_LT(worst, 1e-6) << toString(form) << " " << family->name();
      if (family->dependsOnDuration()) {
        EXPECT_EQ(entries, block.size) << family->name();
        EXPECT_GT(fd.cwiseAbs().maxCoeff(), 1e-2) << family->name();  // a real dependence, tested
      } else {
        EXPECT_EQ(entries, 0) << family->name();
        EXPECT_LT(fd.cwiseAbs().maxCoeff(), 1e-9) << family->name();  // drift, positions: Q(s) only
      }
      const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(problem.numConstraints());
      const nlp::DerivativeCheckResult r = nlp::checkDerivatives(problem, x, lambda, 1.0, 1e-6);
      EXPECT_LT(r.jacobian.max_rel, 1e-5) << toString(form) << " " << family->name();
      EXPECT_LT(r.gradient.max_rel, 1e-5) << toString(form) << " " << family->name();
    }
  }
}

TEST(TrajectoryFormulation, BadSampleCountIsAnInputError) {
  const Hrp2 hrp2;
  TrajectorySettings s = squat(ConstraintFormulation::Sampled, 3);
  s.samples_per_interval = 0;
  EXPECT_THROW(hrp2.setup(s), InputError);
}
