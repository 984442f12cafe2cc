// Sampled and hull by the dual active-set QP: the linear rows in one QP, the quadratic (cone) rows
// checked at its optimum (fixed_row_solve.hpp, docs/forces.md "Sampled and hull").
#include "contacto/forces/fixed_row_solve.hpp"

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "contacto/constraints/formulation.hpp"
#include "contacto/core/error.hpp"
#include "contacto/forces/force_exchange.hpp"
#include "contacto/forces/force_nlp.hpp"
#include "contacto/nlp/dual_active_set.hpp"

namespace contacto {

FixedRowQpSolve solveFixedRowsByQp(const std::shared_ptr<const ForceProblemSetup>& setup_ptr, int max_changes) {
  const ForceProblemSetup& setup = *setup_ptr;
  const ForceProblemSettings& settings = setup.input().settings;
  if (settings.formulation != ConstraintFormulation::Sampled && settings.formulation != ConstraintFormulation::Hull)
    throw LogicError("solveFixedRowsByQp: formulation " + toString(settings.formulation) + " (sampled or hull only)");
  // The direct rows' formulation, as FrictionConstraints builds it: its weights depend on the
  // interval only (sample powers, the Bernstein basis change), evaluated on zero coefficients.
  constraints::FormulationSettings fs;
  fs.formulation = settings.formulation;
  fs.order = setup.order();
  fs.samples = std::max(1, settings.samples_per_interval);
  const std::unique_ptr<constraints::IntervalFormulation> formulation = constraints::makeFormulation(fs);
  constraints::IntervalWeights weights = formulation->makeWeights();
  const int n = setup.order() + 1;
  const int per_slot = formulation->constraintsPerInterval();
  const std::vector<double> zero(static_cast<std::size_t>(n), 0.0);
  std::vector<double> values(static_cast<std::size_t>(per_slot));
  const std::vector<FrictionFunction>& functions = setup.functions();
  const double margin = settings.constraint_margin;

  FixedRowQpSolve out;
  const Eigen::Index direct_rows = static_cast<Eigen::Index>(setup.slots().size()) * per_slot;
  // The linear rows in CSR form, and each one's direct row index.
  std::vector<Eigen::Index> start{0}, columns, direct_of;
  std::vector<double> coefficients, offset, lower;
  std::vector<Eigen::Index> quadratic_of;  // direct rows of the quadratic functions
  Eigen::MatrixXd projected[3];            // W L_a: per_slot x the point's columns
  Eigen::MatrixXd projected_offset;        // W (local_offset)^T: per_slot x 3
  std::size_t slot = 0;
  for (const IntervalTaylorModel& iv : setup.intervals()) {
    formulation->evaluateValues(-iv.h, iv.h, zero, values, weights);
    const Eigen::MatrixXd& W = weights.value;  // per_slot x (K + 1)
    for (const PointTaylorModel& point_model : iv.points) {
      const double mu = setup.mu(point_model.point);
      for (int axis = 0; axis < 3; ++axis)
        projected[axis].noalias() = W * point_model.local_linear[static_cast<std::size_t>(axis)];
      projected_offset.noalias() = W * point_model.local_offset.transpose();
      // The constraint margin shifts u_n's constant coefficient by -margin / mu (W(:, 0) carries it).
      projected_offset.col(2) -= (margin / mu) * W.col(0);
      const auto column_count = static_cast<Eigen::Index>(point_model.columns.size());
      for (const FrictionFunction fn : functions) {
        const Eigen::Index first = static_cast<Eigen::Index>(slot) * per_slot;
        ++slot;
        if (isQuadratic(fn)) {
          for (int r = 0; r < per_slot; ++r) quadratic_of.push_back(first + r);
          continue;
        }
        // sum_m W(r, m) a . u_m(x) / scale (FrictionConstraints::updateSlot with fixed weights).
        const Eigen::Vector3d a = frictionWeights(fn, mu);
        const double inv = 1.0 / setup.functionScale(fn);
        for (int r = 0; r < per_slot; ++r) {
          for (Eigen::Index col = 0; col < column_count; ++col) {
            double v = 0.0;
            for (int axis = 0; axis < 3; ++axis)
              if (a[axis] != 0.0) v += a[axis] * projected[axis](r, col);
            columns.push_back(iv.first_variable + point_model.columns[static_cast<std::size_t>(col)]);
            coefficients.push_back(v * inv);
          }
          start.push_back(static_cast<Eigen::Index>(columns.size()));
          offset.push_back(inv * (a[0] * projected_offset(r, 0) + a[1] * projected_offset(r, 1) + a[2] * projected_offset(r, 2)));
          lower.push_back(0.0);
          direct_of.push_back(first + r);
        }
      }
    }
  }

  nlp::DualActiveSetQp qp;
  {
    Eigen::SparseMatrix<double> lower_triangle;
    Eigen::VectorXd c;
    double f0 = 0.0;
    ForceExchangeSubproblem(setup_ptr).quadraticCost(lower_triangle, c, f0);
    qp.setCost(lower_triangle, c, f0);
  }
  qp.appendRows(start, columns, coefficients, offset, lower);
  nlp::QpSettings qp_settings;
  qp_settings.max_iterations = max_changes;
  nlp::SolverResults res = qp.solve(qp_settings);
  out.linear_rows = static_cast<Eigen::Index>(direct_of.size());
  out.quadratic_rows = static_cast<Eigen::Index>(quadratic_of.size());

  // The QP's rows back in the direct order; the quadratic rows evaluated at x as
  // FrictionConstraints does (the truncated product g~ through the same weights).
  Eigen::VectorXd g = Eigen::VectorXd::Zero(direct_rows), lambda = Eigen::VectorXd::Zero(direct_rows);
  for (std::size_t i = 0; i < direct_of.size(); ++i) {
    g[direct_of[i]] = res.g[static_cast<Eigen::Index>(i)];
    lambda[direct_of[i]] = res.lambda[static_cast<Eigen::Index>(i)];
  }
  if (res.x.size() == setup.numVariables() && !quadratic_of.empty()) {
    Eigen::MatrixXd u(3, n);
    double coef[kMaxTaylorOrder + 1];
    std::size_t next = 0;  // quadratic_of is in slot order
    slot = 0;
    for (const IntervalTaylorModel& iv : setup.intervals()) {
      formulation->evaluateValues(-iv.h, iv.h, zero, values, weights);
      for (const PointTaylorModel& point_model : iv.points) {
        bool have_u = false;
        for (const FrictionFunction fn : functions) {
          const Eigen::Index first = static_cast<Eigen::Index>(slot++) * per_slot;
          if (!isQuadratic(fn)) continue;
          if (!have_u) setup.constraintForceCoefficients(iv, point_model, res.x, u);
          have_u = true;
          frictionCoefficients(fn, setup.mu(point_model.point), u, std::span<double>(coef, static_cast<std::size_t>(n)));
          const double inv = 1.0 / setup.functionScale(fn);
          for (int r = 0; r < per_slot; ++r, ++next) {
            double v = 0.0;
            for (int m = 0; m < n; ++m) v += weights.value(r, m) * coef[m];
            v *= inv;
            g[first + r] = v;
            out.lowest_quadratic_row = std::min(out.lowest_quadratic_row, v);
            if (v < -kQuadraticRowTolerance) ++out.violated_rows;
          }
        }
      }
    }
    if (next != quadratic_of.size()) throw LogicError("solveFixedRowsByQp: quadratic rows miscounted");
  }
  res.g = std::move(g);
  res.lambda = std::move(lambda);
  res.objective *= ForceNlp::objectiveScale(setup);  // the integral itself, as the other paths report
  // The QP numbers its rows among the linear ones only.
  if (res.status != nlp::SolverStatus::Solved) res.message = "fixed-row QP on the linear rows: " + res.message;
  if (res.status == nlp::SolverStatus::Solved && out.violated_rows > 0)
    res.message = "dual active set on the linear rows: " + std::to_string(out.violated_rows) + " of " +
                  std::to_string(out.quadratic_rows) + " cone rows violated at its optimum (lowest " +
                  std::to_string(out.lowest_quadratic_row) + ")";
  out.solver = std::move(res);
  return out;
}

}  // namespace contacto
