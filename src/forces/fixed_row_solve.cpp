// Sampled and hull by the dual active-set QP: the linear rows in one QP, the quadratic (cone) rows
// checked at its optimum (fixed_row_solve.hpp, docs/forces.md "Sampled and hull").
#include "contacto/forces/fixed_row_solve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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
namespace {

// Rounds of tangent planes at the midpoint cone rows (each a QP continued from the previous one);
// the exchange's bound (max_exchange_rounds' default).
constexpr int kMaxTangentPlaneRounds = 40;

}  // namespace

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
  out.linear_rows = static_cast<Eigen::Index>(direct_of.size());
  out.quadratic_rows = static_cast<Eigen::Index>(quadratic_of.size());

  // A cone row whose weights are (1, 0, ..., 0) (a sample at tau = 0: sampled with S odd) is
  // g~_0 = mu^2 u_n(0)^2 - |u_t(0)|^2 itself, the exact cone at the midpoint: with the normal row
  // at the same instant it is the convex set mu u_n(0) >= |u_t(0)|, whose tangent planes
  // (coneTangentPlaneWeights) are valid rows. Where such a row is violated, the plane facing u_t(0)
  // joins the QP (still a relaxation) and the QP continues, as the exchange does with tau fixed
  // (semi-infinite in theta only). Every other cone row is only checked.
  auto isMidpointRow = [&](int r) {
    if (weights.value(r, 0) != 1.0) return false;
    for (int m = 1; m < n; ++m)
      if (weights.value(r, m) != 0.0) return false;
    return true;
  };
  const ForceExchangeSubproblem planes(setup_ptr);
  std::vector<std::size_t> plane_slot;        // per tangent-plane row: its cone slot
  std::vector<Eigen::Index> plane_direct_row;  // ... and the direct row it stands for
  std::vector<double> last_direction(setup.slots().size(), std::numeric_limits<double>::quiet_NaN());
  Eigen::VectorXd g = Eigen::VectorXd::Zero(direct_rows);
  nlp::SolverResults res;
  int changes = 0;
  Eigen::MatrixXd u(3, n);
  // The cone rows at x as FrictionConstraints evaluates them (the truncated product g~ through the
  // same weights) into g, and, with `planes_round` >= 0, the planes of the violated midpoint rows
  // appended to the CSR buffers (cleared first).
  auto evaluateConeRows = [&](const Eigen::VectorXd& x, int planes_round) {
    start.assign(1, 0);
    columns.clear();
    coefficients.clear();
    offset.clear();
    lower.clear();
    const int round = planes_round;
    const bool add_planes = planes_round >= 0;
    out.violated_rows = 0;
    out.lowest_quadratic_row = std::numeric_limits<double>::infinity();
    double coef[kMaxTaylorOrder + 1];
    slot = 0;
    for (const IntervalTaylorModel& iv : setup.intervals()) {
      formulation->evaluateValues(-iv.h, iv.h, zero, values, weights);
      for (const PointTaylorModel& point_model : iv.points) {
        bool have_u = false;
        for (const FrictionFunction fn : functions) {
          const std::size_t this_slot = slot++;
          const Eigen::Index first = static_cast<Eigen::Index>(this_slot) * per_slot;
          if (!isQuadratic(fn)) continue;
          if (!have_u) setup.constraintForceCoefficients(iv, point_model, x, u);
          have_u = true;
          frictionCoefficients(fn, setup.mu(point_model.point), u, std::span<double>(coef, static_cast<std::size_t>(n)));
          const double inv = 1.0 / setup.functionScale(fn);
          for (int r = 0; r < per_slot; ++r) {
            double v = 0.0;
            for (int m = 0; m < n; ++m) v += weights.value(r, m) * coef[m];
            v *= inv;
            g[first + r] = v;
            out.lowest_quadratic_row = std::min(out.lowest_quadratic_row, v);
            if (!(v < -kQuadraticRowTolerance)) continue;
            ++out.violated_rows;
            if (!add_planes || !isMidpointRow(r) || round + 1 >= kMaxTangentPlaneRounds) continue;
            const double theta = std::atan2(u(1, 0), u(0, 0));  // u_t at tau = 0
            // The same plane again: violated at its own row (the QP's tolerance), not a missing row.
            if (std::abs(theta - last_direction[this_slot]) <= 1e-12) continue;
            last_direction[this_slot] = theta;
            double o = 0.0, l = 0.0;
            planes.linearRow(0, this_slot, sip::Cut{0.0, theta}, columns, coefficients, o, l);
            start.push_back(static_cast<Eigen::Index>(columns.size()));
            offset.push_back(o);
            lower.push_back(l);
            plane_slot.push_back(this_slot);
            plane_direct_row.push_back(first + r);
          }
        }
      }
    }
  };
  for (int round = 0;; ++round) {
    qp_settings.max_iterations = std::max(0, max_changes - changes);  // a budget over all rounds
    res = qp.solve(qp_settings);
    changes += res.iterations;
    ++out.rounds;
    if (res.status != nlp::SolverStatus::Solved || quadratic_of.empty()) break;
    evaluateConeRows(res.x, round);
    if (offset.empty()) break;  // every cone row holds, or none can gain a plane
    out.tangent_planes += static_cast<Eigen::Index>(offset.size());
    qp.appendRows(start, columns, coefficients, offset, lower);
  }

  // A QP that stopped unsolved after planes were added: the cone rows at its last iterate.
  if (res.status != nlp::SolverStatus::Solved && res.x.size() == setup.numVariables() && !quadratic_of.empty())
    evaluateConeRows(res.x, -1);
  // The QP's rows back in the direct order (the linear rows' multipliers as they are; a midpoint
  // cone row's from its planes': at the boundary mu u_n = |u_t|, d(g~_0 / W^2) = (2 |u_t| / W)
  // d(plane / W), so lambda_cone = sum lambda_plane W / (2 |u_t(0)|)).
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(direct_rows);
  if (res.g.size() == qp.rowCount()) {
    for (std::size_t i = 0; i < direct_of.size(); ++i) {
      g[direct_of[i]] = res.g[static_cast<Eigen::Index>(i)];
      lambda[direct_of[i]] = res.lambda[static_cast<Eigen::Index>(i)];
    }
    for (std::size_t p = 0; p < plane_slot.size(); ++p) {
      const double l = res.lambda[static_cast<Eigen::Index>(direct_of.size() + p)];
      if (l == 0.0) continue;
      const FrictionSlot where = setup.slots()[plane_slot[p]];
      const IntervalTaylorModel& iv = setup.intervals()[static_cast<std::size_t>(where.interval)];
      setup.constraintForceCoefficients(iv, iv.points[static_cast<std::size_t>(where.point)], res.x, u);
      const double tangential = std::hypot(u(0, 0), u(1, 0));
      if (tangential > 0.0) lambda[plane_direct_row[p]] += l * setup.referenceForce() / (2.0 * tangential);
    }
  }
  res.iterations = changes;
  res.g = std::move(g);
  res.lambda = std::move(lambda);
  res.objective *= ForceNlp::objectiveScale(setup);  // the integral itself, as the other paths report
  // The QP numbers its rows among the linear ones (and the planes) only.
  if (res.status != nlp::SolverStatus::Solved) res.message = "fixed-row QP on the linear rows: " + res.message;
  if (res.status == nlp::SolverStatus::Solved && out.violated_rows > 0)
    res.message = "dual active set on the linear rows: " + std::to_string(out.violated_rows) + " of " +
                  std::to_string(out.quadratic_rows) + " cone rows violated at its optimum (lowest " +
                  std::to_string(out.lowest_quadratic_row) + ")";
  out.solver = std::move(res);
  return out;
}

}  // namespace contacto
