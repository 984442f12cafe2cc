#pragma once
/// \file
/// Sampled and hull by the dual active-set QP (docs/forces.md "Sampled and hull"). Their rows sit
/// at fixed weights (sample instants, Bernstein coefficients), so every row is known before the
/// solve:
///  - the linear functions (normal force, pyramid faces): sum_m W_m a . u_m(x) / scale, linear in
///    x. With the pyramid every row is linear and the problem IS a strictly convex QP: its
///    optimum (or its infeasibility) is the direct problem's, exactly.
///  - the exact cone's rows: sum_m W_m g~_m(x) / W^2 with g~ the order-K truncated product
///    mu^2 u_n^2 - |u_t|^2 (the direct rows' definition), a quadratic in x that is in general
///    indefinite: not a QP row. They are left out of the QP and CHECKED at its optimum. The QP
///    over the linear rows alone is a relaxation of the direct problem (a superset of its feasible
///    set, the same convex cost), so: QP infeasible => the direct problem is infeasible; the QP's
///    optimum satisfying every cone row => it is the direct problem's (global) optimum. Otherwise
///    the result is inconclusive and the caller solves the direct rows (IPOPT).
///    One exception: a cone row at a sample tau = 0 (sampled, S odd; S = 1 has only that one) is
///    the exact cone at the midpoint, mu^2 u_n(0)^2 >= |u_t(0)|^2 with u_n(0) >= 0: convex. Where
///    it is violated, its tangent plane facing u_t(0) joins the QP (a valid row: still a
///    relaxation) and the QP continues, until no such row is violated (the exchange of
///    docs/forces.md with tau fixed: semi-infinite in theta only). With S = 1 the result is then
///    always conclusive.
/// Nothing here changes the problem solved: the rows are FrictionConstraints' direct rows, value
/// for value (test FixedRowSolve.*).
#include <limits>
#include <memory>

#include <Eigen/Core>

#include "contacto/forces/force_setup.hpp"
#include "contacto/nlp/solver_results.hpp"

namespace contacto {

/// The outcome of solveFixedRowsByQp.
struct FixedRowQpSolve {
  /// The QP's results in the DIRECT rows' order (FrictionConstraints(setup): slot by slot, the
  /// formulation's rows of each): x, objective (the force integral [N^2 s]), g of every row (the
  /// quadratic rows' values computed at x), lambda (0 for the quadratic rows but the midpoint
  /// rows, whose multipliers come from their tangent planes'), iterations = active-set changes
  /// over all rounds. Status Solved also when a quadratic row is violated (see conclusive()).
  nlp::SolverResults solver;
  Eigen::Index linear_rows = 0;     ///< rows in the QP
  Eigen::Index quadratic_rows = 0;  ///< cone rows checked at the QP's optimum
  Eigen::Index violated_rows = 0;   ///< of them, below -kQuadraticRowTolerance at the end
  /// Tangent planes added at the midpoint cone rows (sampled, S odd), and the QP solves.
  Eigen::Index tangent_planes = 0;
  int rounds = 0;
  /// Lowest value of a quadratic row at x (scaled as the direct rows: g~ / W^2); +inf if none.
  double lowest_quadratic_row = std::numeric_limits<double>::infinity();
  /// The QP decides the direct problem: infeasible, or solved with every quadratic row holding.
  bool conclusive() const {
    return solver.status == nlp::SolverStatus::Infeasible ||
           (solver.status == nlp::SolverStatus::Solved && violated_rows == 0);
  }
};

/// A quadratic row (scaled, dimensionless: g~ / W^2) holds at the QP's optimum when its value is
/// at least -this: the QP's own feasibility tolerance (1e-9 per unit row norm), far below IPOPT's
/// constraint tolerance on the same rows.
inline constexpr double kQuadraticRowTolerance = 1e-9;

/// The setup's sampled or hull rows (LogicError for another formulation): the linear ones into one
/// nlp::DualActiveSetQp on the cost (ForceExchangeSubproblem::quadraticCost), solved from the
/// cost's unconstrained minimizer; the quadratic ones checked at its optimum. max_changes bounds
/// the active-set changes over all rounds (status IterationLimit: inconclusive).
FixedRowQpSolve solveFixedRowsByQp(const std::shared_ptr<const ForceProblemSetup>& setup, int max_changes);

}  // namespace contacto
