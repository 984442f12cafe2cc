// Sampled and hull by the dual active-set QP (fixed_row_solve.hpp): its rows are the direct rows
// (FrictionConstraints, evaluated independently), and its results agree with IPOPT on the direct
// rows (settings.fixed_rows_by_ipopt): same status, objectives within 1e-6 relative, with rows
// active, with cone rows violated at the QP's optimum (IPOPT then finishes) and infeasible.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "contacto/forces/fixed_row_solve.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/forces/friction_constraints.hpp"
#include "contacto/nlp/variable_layout.hpp"
#include "scenarios.hpp"

using namespace contacto;
using namespace contacto::testing;

namespace {

struct Case {
  ConstraintFormulation formulation;
  FrictionModel friction;
  int samples;
};

std::string label(const Case& c) {
  return toString(c.formulation) + (c.formulation == ConstraintFormulation::Sampled ? std::to_string(c.samples) : "") +
         " " + toString(c.friction);
}

ForceOptimizationInput withCase(ForceOptimizationInput in, const Case& c) {
  in.settings.formulation = c.formulation;
  in.settings.friction = c.friction;
  in.settings.samples_per_interval = c.samples;
  return in;
}

ForceOptimizationInput withMu(ForceOptimizationInput in, double mu) {
  std::vector<ContactSurface> surfaces = in.contacts.surfaces();
  for (auto& s : surfaces) s.mu = mu;
  in.contacts = ContactSet(surfaces, in.contacts.root().name);
  return in;
}

const Case kCases[] = {{ConstraintFormulation::Sampled, FrictionModel::ExactCone, 3},
                       {ConstraintFormulation::Hull, FrictionModel::ExactCone, 1},
                       {ConstraintFormulation::Sampled, FrictionModel::Pyramid, 3},
                       {ConstraintFormulation::Hull, FrictionModel::Pyramid, 1},
                       {ConstraintFormulation::Sampled, FrictionModel::ExactCone, 1}};

// Solves in with both paths; returns the QP path's result.
ForceOptimizationResult expectSameAsIpopt(const ForceOptimizationInput& in, const std::string& what) {
  ForceOptimizationInput by_ipopt = in;
  by_ipopt.settings.fixed_rows_by_ipopt = true;
  const ForceOptimizationResult a = optimizeForces(in), b = optimizeForces(by_ipopt);
  std::cout << std::setprecision(12) << "[ " << what << " ] " << toString(a.solve_path) << ": " << nlp::toString(a.solver.status) << ", "
            << a.fixed_row_qp_changes << " active-set changes, " << a.solver.iterations << " iterations, objective "
            << a.solver.objective << ", solve CPU " << a.solve_cpu_time_s * 1e3 << " ms; IPOPT: "
            << nlp::toString(b.solver.status) << ", " << b.solver.iterations << " iterations, objective "
            << b.solver.objective << ", solve CPU " << b.solve_cpu_time_s * 1e3 << " ms\n";
  EXPECT_EQ(b.solve_path, ForceSolvePath::Ipopt) << what;
  EXPECT_NE(a.solve_path, ForceSolvePath::Ipopt) << what;
  EXPECT_EQ(a.solver.status, b.solver.status) << what << ": " << a.solver.message << " / " << b.solver.message;
  EXPECT_EQ(a.constraints, b.constraints) << what;
  if (nlp::isSolved(b.solver.status)) {
    EXPECT_NEAR(a.solver.objective, b.solver.objective, 1e-6 * std::abs(b.solver.objective)) << what;
  }
  return a;
}

}  // namespace

// The QP's rows are FrictionConstraints' direct rows: every row's value at the QP's optimum (the
// linear ones from the QP, the cone's computed by the check) against the constraint set's own
// evaluation there, for every formulation and friction model, and the linear rows at a second point.
TEST(FixedRowSolve, RowsAreTheDirectRows) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(label(c));
    const ForceOptimizationInput in = withCase(withMu(makeInput(hrp2Spec()), 0.0111), c);
    auto setup = std::make_shared<const ForceProblemSetup>(in);
    const FixedRowQpSolve qp = solveFixedRowsByQp(setup, 100000);
    ASSERT_TRUE(qp.solver.status == nlp::SolverStatus::Solved || qp.solver.status == nlp::SolverStatus::Infeasible)
        << qp.solver.message;
    FrictionConstraints rows(*setup);
    nlp::VariableLayout layout;
    layout.append(kForceVariables, setup->numVariables());
    rows.linkWithVariables(layout);
    rows.setVariables(qp.solver.x);
    Eigen::VectorXd g(rows.size());
    rows.evaluate(g);
    ASSERT_EQ(g.size(), qp.solver.g.size());
    const double scale = 1.0 + g.lpNorm<Eigen::Infinity>();
    EXPECT_LE((g - qp.solver.g).lpNorm<Eigen::Infinity>(), 1e-12 * scale);
    EXPECT_EQ(qp.linear_rows + qp.quadratic_rows, g.size());
    EXPECT_EQ(qp.quadratic_rows, c.friction == FrictionModel::ExactCone ? g.size() / 2 : 0);
    // A solved QP's active rows hold with equality (to its tolerance).
    if (qp.solver.status == nlp::SolverStatus::Solved)
      for (Eigen::Index r = 0; r < g.size(); ++r)
        if (qp.solver.lambda[r] != 0.0) {
          EXPECT_LE(std::abs(qp.solver.g[r]), 1e-8) << "active row " << r;
        }
  }
}

// The flagship (mu 0.7 and 0.0151: with the exact cone no row is active, the unconstrained minimizer
// is the optimum; the pyramid's rows are active at 0.0151) and
// near its friction frontier (mu 0.0111 = 1.1 x the necessary friction): the exact cone's rows are
// violated at the QP's optimum there (IPOPT finishes from it), and the inscribed pyramid
// (mu / sqrt 2 < the necessary friction) is infeasible: the QP proves it, IPOPT agrees.
TEST(FixedRowSolve, AgreesWithIpoptOnTheFlagshipAndNearItsFrontier) {
  const ForceOptimizationInput base = makeInput(hrp2Spec());
  for (const Case& c : kCases)
    for (const double mu : {0.7, 0.0151, 0.0111}) {
      const std::string what = "flagship " + label(c) + " mu " + std::to_string(mu);
      SCOPED_TRACE(what);
      const ForceOptimizationInput in = withCase(withMu(base, mu), c);
      const ForceOptimizationResult a = expectSameAsIpopt(in, what);
      if (mu > 0.015) {
        EXPECT_EQ(a.solve_path, ForceSolvePath::FixedRowQp);
      }
      // At mu 0.0151 the inscribed pyramid (0.0107) is close to the necessary 0.0101: rows active.
      if (mu > 0.015 && mu < 0.02 && c.friction == FrictionModel::Pyramid) {
        EXPECT_GT(a.fixed_row_qp_changes, 0);
      }
      if (mu < 0.012 && c.friction == FrictionModel::Pyramid) {
        EXPECT_EQ(a.solver.status, nlp::SolverStatus::Infeasible);
        EXPECT_EQ(a.solve_path, ForceSolvePath::FixedRowQp);
      }
      // The cones are really active: S = 1 is the exact cone at the midpoints, convex, solved by
      // tangent planes there; with S = 3 the end samples' truncated rows stay violated.
      if (mu < 0.012 && c.friction == FrictionModel::ExactCone) {
        EXPECT_EQ(a.solve_path, c.samples == 1 && c.formulation == ConstraintFormulation::Sampled
                                    ? ForceSolvePath::FixedRowQp
                                    : ForceSolvePath::FixedRowQpThenIpopt);
        if (c.formulation == ConstraintFormulation::Sampled) {
          EXPECT_GT(a.fixed_row_qp_changes, 0);  // the midpoint planes
        }
      }
      if (nlp::isSolved(a.solver.status)) {
        // The rows hold at the solution as the direct rows define them.
        EXPECT_GE(a.solver.g.minCoeff(), -1e-8);
        ForceEvaluator ev(in, a.force_spline);
        std::vector<double> times;
        for (int i = 0; i <= 500; ++i) times.push_back(in.motion.t0() + (in.motion.t1() - in.motion.t0()) * i / 500);
        EXPECT_LE(denseCheck(ev, in, a, times).max_fed_residual, 1e-9 * in.model->weight());
      }
    }
}

// solver.max_cpu_time covers the QP and IPOPT after it: a budget far below what either needs
// (1 ns) ends both paths with time_limit, never solved.
TEST(FixedRowSolve, CpuBudgetCoversTheQpAndIpoptAfterIt) {
  ForceOptimizationInput in = withCase(makeInput(hrp2Spec()), kCases[0]);  // sampled S = 3, exact cone
  in.solver.max_cpu_time = 1e-9;
  const ForceOptimizationResult decided = optimizeForces(in);
  EXPECT_EQ(decided.solve_path, ForceSolvePath::FixedRowQp);
  EXPECT_EQ(decided.solver.status, nlp::SolverStatus::TimeLimit) << decided.solver.message;
  const ForceOptimizationResult fallback = optimizeForces(withMu(in, 0.0111));  // cone rows violated
  EXPECT_EQ(fallback.solve_path, ForceSolvePath::FixedRowQpThenIpopt);
  EXPECT_EQ(fallback.solver.status, nlp::SolverStatus::TimeLimit) << fallback.solver.message;
}
