// The dual active-set method (Goldfarb-Idnani) in range-space form; see dual_active_set.hpp.
#include "contacto/nlp/dual_active_set.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "contacto/core/error.hpp"

namespace contacto::nlp {
namespace {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The objective must be quadratic and the rows linear: checked at one point against the model
// read at x = 0, to this relative precision (rounding of the components' own arithmetic).
constexpr double kModelCheckTolerance = 1e-8;

bool close(double a, double b) { return std::abs(a - b) <= kModelCheckTolerance * (1.0 + std::abs(a) + std::abs(b)); }

}  // namespace

double DualActiveSetQp::normalDot(int k, const Eigen::VectorXd& v) const {
  const Row& r = rows_[static_cast<std::size_t>(k)];
  double s = 0.0;
  const auto row = static_cast<std::size_t>(r.row);
  for (Eigen::Index e = row_start_[row]; e < row_start_[row + 1]; ++e)
    s += row_values_[static_cast<std::size_t>(e)] * v[row_columns_[static_cast<std::size_t>(e)]];
  return r.sign * s;
}

void DualActiveSetQp::scatterNormal(int k, Eigen::VectorXd& dense) const {
  const Row& r = rows_[static_cast<std::size_t>(k)];
  const auto row = static_cast<std::size_t>(r.row);
  for (Eigen::Index e = row_start_[row]; e < row_start_[row + 1]; ++e)
    dense[row_columns_[static_cast<std::size_t>(e)]] += r.sign * row_values_[static_cast<std::size_t>(e)];  // dense is 0 here
}

void DualActiveSetQp::clearNormal(int k, Eigen::VectorXd& dense) const {
  const auto row = static_cast<std::size_t>(rows_[static_cast<std::size_t>(k)].row);
  for (Eigen::Index e = row_start_[row]; e < row_start_[row + 1]; ++e) dense[row_columns_[static_cast<std::size_t>(e)]] = 0.0;
}

void DualActiveSetQp::coldStart() {
  active_.clear();
  u_.resize(0);
  x_ = x_free_;
}

void DualActiveSetQp::load(Problem& problem, std::span<const Eigen::Index> previous_rows) {
  if (!problem.finalized()) throw LogicError("DualActiveSetQp::load: the problem is not finalized");
  const Eigen::Index n = problem.numVariables(), m = problem.numConstraints();
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::isfinite(problem.variableLower()[i]) || std::isfinite(problem.variableUpper()[i]))
      throw LogicError("DualActiveSetQp: variable " + std::to_string(i) + " is bounded (only free variables)");

  // The model at x = 0.
  problem.setVariables(Eigen::VectorXd::Zero(n));
  const double f0 = problem.objective();
  Eigen::VectorXd c(n), g0(m), jac(problem.jacobianNonZeros()), hess(problem.hessianNonZeros());
  problem.gradient(c);
  problem.constraints(g0);
  problem.jacobianValues(jac);
  problem.hessianValues(1.0, Eigen::VectorXd::Zero(m), hess);

  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<std::size_t>(std::max(jac.size(), hess.size())));
  const auto& js = problem.jacobianStructure();
  for (std::size_t e = 0; e < js.size(); ++e) trip.emplace_back(js[e].row, js[e].col, jac[static_cast<Eigen::Index>(e)]);
  RowMatrix C(m, n);
  C.setFromTriplets(trip.begin(), trip.end());

  // The cost: unchanged (the exchange's rounds) when its Hessian entries, gradient and value at 0
  // are bitwise the previous ones; then H is neither rebuilt nor refactored.
  const bool same_cost = have_factor_ && n == n_ && f0 == f0_ && c == c_ && hess.size() == hess_values_.size() &&
                         hess == hess_values_ &&
                         problem.hessianStructure() == hess_structure_;
  if (!same_cost) {
    trip.clear();
    const auto& hs = problem.hessianStructure();
    for (std::size_t e = 0; e < hs.size(); ++e) {
      const double v = hess[static_cast<Eigen::Index>(e)];
      if (v != 0.0) trip.emplace_back(std::max(hs[e].row, hs[e].col), std::min(hs[e].row, hs[e].col), v);
    }
    Eigen::SparseMatrix<double> H(n, n);
    H.setFromTriplets(trip.begin(), trip.end());
    // Quadratic objective and linear rows: checked at the problem's initial point (once per cost:
    // the rounds of an exchange only add rows of the same kind).
    const Eigen::VectorXd& xi = problem.initialValues();
    if (xi.size() == n && xi.squaredNorm() > 0.0) {
      problem.setVariables(xi);
      const Eigen::VectorXd Hx = H.selfadjointView<Eigen::Lower>() * xi;
      Eigen::VectorXd gi(m), gradi(n);
      problem.constraints(gi);
      problem.gradient(gradi);
      const Eigen::VectorXd gm = g0 + C * xi, gradm = Hx + c;
      bool ok = close(problem.objective(), f0 + c.dot(xi) + 0.5 * xi.dot(Hx));
      for (Eigen::Index i = 0; ok && i < m; ++i) ok = close(gi[i], gm[i]);
      for (Eigen::Index i = 0; ok && i < n; ++i) ok = close(gradi[i], gradm[i]);
      if (!ok)
        throw LogicError("DualActiveSetQp: the problem is not a QP (objective not quadratic or a row not linear)");
    }
    H_ = std::move(H);
    hess_values_ = hess;
    hess_structure_ = problem.hessianStructure();
    c_ = c;
    f0_ = f0;
    factor();
  }

  std::vector<Row> rows;
  std::vector<int> lower_of(static_cast<std::size_t>(m), -1), upper_of(static_cast<std::size_t>(m), -1);
  const Eigen::VectorXd& gl = problem.constraintLower();
  const Eigen::VectorXd& gu = problem.constraintUpper();
  for (Eigen::Index i = 0; i < m; ++i) {
    const double norm = C.row(i).norm();
    if (std::isfinite(gl[i]) && gl[i] == gu[i])
      throw LogicError("DualActiveSetQp: row " + std::to_string(i) + " is an equality (only inequality rows)");
    if (std::isfinite(gl[i])) {
      lower_of[static_cast<std::size_t>(i)] = static_cast<int>(rows.size());
      rows.push_back({i, 1.0, gl[i] - g0[i], norm});
    }
    if (std::isfinite(gu[i])) {
      upper_of[static_cast<std::size_t>(i)] = static_cast<int>(rows.size());
      rows.push_back({i, -1.0, -(gu[i] - g0[i]), norm});
    }
  }

  // Carry the active set over when every active row is still there, unchanged (coefficients and
  // bound bitwise: the same cut evaluated by the same code).
  bool keep = same_cost && !previous_rows.empty() && static_cast<Eigen::Index>(previous_rows.size()) == m_;
  std::vector<int> active = active_;
  for (std::size_t j = 0; keep && j < active.size(); ++j) {
    const Row& old = rows_[static_cast<std::size_t>(active[j])];
    const Eigen::Index i = previous_rows[static_cast<std::size_t>(old.row)];
    if (i < 0 || i >= m) {
      keep = false;
      break;
    }
    const int k = old.sign > 0 ? lower_of[static_cast<std::size_t>(i)] : upper_of[static_cast<std::size_t>(i)];
    keep = k >= 0 && rows[static_cast<std::size_t>(k)].b == old.b;
    RowMatrix::InnerIterator a(C, i);
    const auto old_row = static_cast<std::size_t>(old.row);
    Eigen::Index e = row_start_[old_row];
    for (; keep && a && e < row_start_[old_row + 1]; ++a, ++e)
      keep = a.index() == row_columns_[static_cast<std::size_t>(e)] && a.value() == row_values_[static_cast<std::size_t>(e)];
    keep = keep && !a && e == row_start_[old_row + 1];
    active[j] = k;
  }

  n_ = n;
  m_ = m;
  row_start_.assign(C.outerIndexPtr(), C.outerIndexPtr() + m + 1);
  row_columns_.assign(C.innerIndexPtr(), C.innerIndexPtr() + C.nonZeros());
  row_values_.assign(C.valuePtr(), C.valuePtr() + C.nonZeros());
  g0_.assign(g0.data(), g0.data() + m);
  gl_.assign(gl.data(), gl.data() + m);
  gu_.assign(gu.data(), gu.data() + m);
  rows_ = std::move(rows);
  lower_of_ = std::move(lower_of);
  upper_of_ = std::move(upper_of);
  resizeScratch();
  priced_rows_ = 0;  // rows are renumbered by a load: price them all first
  if (keep) {
    active_ = std::move(active);
    ++warm_loads_;
  } else {
    coldStart();
  }
}

void DualActiveSetQp::factor() {
  llt_.compute(H_);
  ++factorizations_;
  have_factor_ = llt_.info() == Eigen::Success;
  if (!have_factor_) throw LogicError("DualActiveSetQp: the objective's Hessian is not positive definite");
  x_free_ = -llt_.solve(c_);
}

void DualActiveSetQp::resizeScratch() {
  if (a_dense_.size() != n_) a_dense_ = Eigen::VectorXd::Zero(n_);
  w_.resize(n_);
  z_.resize(n_);
  slack_.resize(m_);
}

void DualActiveSetQp::setCost(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& c, double f0) {
  const Eigen::Index n = c.size();
  if (lower.rows() != n || lower.cols() != n)
    throw LogicError("DualActiveSetQp::setCost: H is " + std::to_string(lower.rows()) + " x " +
                     std::to_string(lower.cols()) + ", c has " + std::to_string(n) + " entries");
  if (!c.allFinite() || !std::isfinite(f0)) throw LogicError("DualActiveSetQp::setCost: c or f0 not finite");
  H_ = lower;  // only its lower triangle is read (the factorization's and the objective's Lower views)
  c_ = c;
  f0_ = f0;
  hess_values_.resize(0);
  hess_structure_.clear();  // a later load() sees another cost and refactors
  n_ = n;
  m_ = 0;
  row_start_.assign(1, 0);
  row_columns_.clear();
  row_values_.clear();
  g0_.clear();
  gl_.clear();
  gu_.clear();
  rows_.clear();
  lower_of_.clear();
  upper_of_.clear();
  factor();
  coldStart();
  resizeScratch();
  priced_rows_ = 0;
}

void DualActiveSetQp::appendRows(std::span<const Eigen::Index> start, std::span<const Eigen::Index> columns,
                                 std::span<const double> values, std::span<const double> offset,
                                 std::span<const double> lower) {
  if (!have_factor_) throw LogicError("DualActiveSetQp::appendRows: setCost() first");
  const std::size_t added = lower.size();
  if (start.size() != added + 1 || offset.size() != added || start.front() != 0 ||
      static_cast<std::size_t>(start.back()) != columns.size() || columns.size() != values.size())
    throw LogicError("DualActiveSetQp::appendRows: inconsistent row arrays");
  const Eigen::Index base = row_start_.back();
  for (std::size_t i = 0; i < added; ++i) {
    const Eigen::Index row = m_ + static_cast<Eigen::Index>(i);
    for (Eigen::Index e = start[i]; e < start[i + 1]; ++e) {
      const Eigen::Index col = columns[static_cast<std::size_t>(e)];
      const double v = values[static_cast<std::size_t>(e)];
      if (col < 0 || col >= n_ || !std::isfinite(v))
        throw LogicError("DualActiveSetQp::appendRows: row " + std::to_string(row) + ": column " +
                         std::to_string(col) + " of " + std::to_string(n_) + " or a value not finite");
      row_columns_.push_back(col);
      row_values_.push_back(v);
      a_dense_[col] += v;  // repeated columns add up, as in a problem's Jacobian
    }
    double norm2 = 0.0;
    for (Eigen::Index e = start[i]; e < start[i + 1]; ++e) {
      double& d = a_dense_[columns[static_cast<std::size_t>(e)]];
      norm2 += d * d;
      d = 0.0;  // counted once; a_dense_ is zero again after the row
    }
    row_start_.push_back(base + start[i + 1]);
    if (!std::isfinite(offset[i]) || !std::isfinite(lower[i]))
      throw LogicError("DualActiveSetQp::appendRows: row " + std::to_string(row) + ": offset or bound not finite");
    g0_.push_back(offset[i]);
    gl_.push_back(lower[i]);
    gu_.push_back(std::numeric_limits<double>::infinity());
    lower_of_.push_back(static_cast<int>(rows_.size()));
    upper_of_.push_back(-1);
    rows_.push_back({row, 1.0, lower[i] - offset[i], std::sqrt(norm2)});
  }
  m_ += static_cast<Eigen::Index>(added);
  resizeScratch();
}

void DualActiveSetQp::appendActive(int k, double multiplier, const Eigen::VectorXd& w, const Eigen::VectorXd& s,
                                   double d) {
  const Eigen::Index q = static_cast<Eigen::Index>(active_.size());
  if (q == R_.cols() || V_.rows() != n_) {  // grows by doubling: no allocation in most rounds
    const Eigen::Index capacity = std::max<Eigen::Index>(2 * q, 32);
    V_.conservativeResize(n_, capacity);
    R_.conservativeResize(capacity, capacity);
    y_.conservativeResize(capacity);
    r_.conservativeResize(capacity);
  }
  V_.col(q) = w;
  R_.col(q).head(q) = s.head(q);
  R_(q, q) = d;
  active_.push_back(k);
  u_.conservativeResize(q + 1);
  u_[q] = multiplier;
}

void DualActiveSetQp::dropActive(Eigen::Index position) {
  const Eigen::Index q = static_cast<Eigen::Index>(active_.size());
  for (Eigen::Index j = position; j + 1 < q; ++j) {
    V_.col(j) = V_.col(j + 1);
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    u_[j] = u_[j + 1];
  }
  // R without column `position` is upper Hessenberg from there: rotate rows j, j + 1 to zero the
  // subdiagonal (R^T R = S is unchanged by an orthogonal transformation from the left).
  for (Eigen::Index j = position; j + 1 < q; ++j) {
    const double a = R_(j, j), b = R_(j + 1, j);
    const double rho = std::hypot(a, b);
    if (rho == 0.0) continue;
    const double cs = a / rho, sn = b / rho;
    for (Eigen::Index col = j; col + 1 < q; ++col) {
      const double p = R_(j, col), r = R_(j + 1, col);
      R_(j, col) = cs * p + sn * r;
      R_(j + 1, col) = -sn * p + cs * r;
    }
    R_(j + 1, j) = 0.0;
  }
  active_.erase(active_.begin() + position);
  u_.conservativeResize(q - 1);
}

void DualActiveSetQp::refresh() {
  const Eigen::Index q = static_cast<Eigen::Index>(active_.size());
  if (q == 0) {
    x_ = x_free_;
    return;
  }
  // N^T (x_free + V u) = b_A  <=>  S u = b_A - N^T x_free.
  Eigen::Ref<Eigen::VectorXd> u = y_.head(q);
  for (Eigen::Index j = 0; j < q; ++j) {
    const int k = active_[static_cast<std::size_t>(j)];
    u[j] = rows_[static_cast<std::size_t>(k)].b - normalDot(k, x_free_);
  }
  const auto R = R_.topLeftCorner(q, q);
  R.triangularView<Eigen::Upper>().transpose().solveInPlace(u);
  R.triangularView<Eigen::Upper>().solveInPlace(u);
  u_ = u;
  x_ = x_free_;
  x_.noalias() += V_.leftCols(q) * u_;
}

SolverResults DualActiveSetQp::solve(const Problem& problem, const QpSettings& settings) {
  if (!have_factor_ || problem.numVariables() != n_ || problem.numConstraints() != m_)
    throw LogicError("DualActiveSetQp::solve: load() this problem first");
  return solve(settings);
}

SolverResults DualActiveSetQp::solve(const QpSettings& settings) {
  if (!have_factor_) throw LogicError("DualActiveSetQp::solve: load() or setCost() first");
  const auto start = std::chrono::steady_clock::now();
  SolverResults out;
  out.status = SolverStatus::Error;
  bool refreshed = false;
  int iterations = 0;
  // Partial pricing: each iteration prices the candidate rows only (the rows new since the last
  // solve, then those found violated by the last full pass); a full pass over all rows runs when
  // no candidate is violated, and only a full pass may end the solve. The dual method converges
  // with any violated row added, so this only changes which one is added first.
  candidates_.clear();
  for (std::size_t k = priced_rows_; k < rows_.size(); ++k) candidates_.push_back(static_cast<int>(k));
  for (;;) {
    int p = -1;
    double worst = -settings.feasibility_tolerance;
    for (const int k : candidates_) {
      const Row& r = rows_[static_cast<std::size_t>(k)];
      if (r.norm == 0.0) continue;  // judged by the full pass
      const double v = (normalDot(k, x_) - r.b) / r.norm;
      if (v < worst) {
        worst = v;
        p = k;
      }
    }
    if (p < 0) {  // full pass: the most violated row (per unit norm of its coefficients)
      for (Eigen::Index i = 0; i < m_; ++i) {
        double s = 0.0;
        for (Eigen::Index e = row_start_[static_cast<std::size_t>(i)]; e < row_start_[static_cast<std::size_t>(i) + 1]; ++e)
          s += row_values_[static_cast<std::size_t>(e)] * x_[row_columns_[static_cast<std::size_t>(e)]];
        slack_[i] = s;
      }
      candidates_.clear();
      for (std::size_t k = 0; k < rows_.size(); ++k) {
        const Row& r = rows_[k];
        if (r.norm == 0.0) {
          if (r.b > settings.feasibility_tolerance) {  // 0 >= b > 0: no x satisfies it
            out.status = SolverStatus::Infeasible;
            out.message = "dual active set: row " + std::to_string(r.row) + " has no coefficients and is violated";
            break;
          }
          continue;
        }
        const double v = (r.sign * slack_[r.row] - r.b) / r.norm;
        if (v < -settings.feasibility_tolerance) candidates_.push_back(static_cast<int>(k));
        if (v < worst) {
          worst = v;
          p = static_cast<int>(k);
        }
      }
    }
    if (out.status == SolverStatus::Infeasible) break;
    if (p < 0) {
      if (refreshed) {
        out.status = SolverStatus::Solved;
        out.message = "dual active set: solved, " + std::to_string(active_.size()) + " active rows";
        break;
      }
      refresh();  // then check the rows again at the exact optimum of the active set
      refreshed = true;
      continue;
    }
    refreshed = false;
    if (iterations >= settings.max_iterations) {
      out.status = SolverStatus::IterationLimit;
      out.message = "dual active set: " + std::to_string(settings.max_iterations) + " active-set changes";
      refresh();
      break;
    }

    // Add row p: w = H^-1 a_p; primal direction z = w - V r, dual direction r = S^-1 N^T w.
    scatterNormal(p, a_dense_);
    w_ = llt_.solve(a_dense_);
    clearNormal(p, a_dense_);
    const double aw = normalDot(p, w_);
    const double b_p = rows_[static_cast<std::size_t>(p)].b;
    double u_p = 0.0;
    bool infeasible = false;
    for (;;) {
      const Eigen::Index q = static_cast<Eigen::Index>(active_.size());
      if (y_.size() < q + 1) {
        y_.conservativeResize(q + 1);
        r_.conservativeResize(q + 1);
      }
      for (Eigen::Index j = 0; j < q; ++j) y_[j] = normalDot(active_[static_cast<std::size_t>(j)], w_);
      const auto R = R_.topLeftCorner(q, q);
      Eigen::Ref<Eigen::VectorXd> s = y_.head(q);
      R.triangularView<Eigen::Upper>().transpose().solveInPlace(s);  // s = R^-T N^T w
      Eigen::Ref<Eigen::VectorXd> r = r_.head(q);
      r = s;
      R.triangularView<Eigen::Upper>().solveInPlace(r);  // r = S^-1 N^T w
      z_ = w_;
      if (q > 0) z_.noalias() -= V_.leftCols(q) * r;
      const double zn = normalDot(p, z_);
      const bool dependent = !(zn > settings.dependence_tolerance * aw);
      // Largest dual step that keeps the active multipliers >= 0 (row `drop` reaches 0).
      double t_dual = kInf;
      Eigen::Index drop = -1;
      for (Eigen::Index j = 0; j < q; ++j)
        if (r[j] > 0.0 && u_[j] / r[j] < t_dual) {
          t_dual = u_[j] / r[j];
          drop = j;
        }
      const double t_primal = dependent ? kInf : -(normalDot(p, x_) - b_p) / zn;
      const double t = std::min(t_dual, t_primal);
      if (!std::isfinite(t)) {
        infeasible = true;
        break;
      }
      ++iterations;
      if (q > 0) u_.head(q) -= t * r;
      u_p += t;
      if (!dependent) x_ += t * z_;
      if (t_primal <= t_dual) {
        appendActive(p, u_p, w_, y_, std::sqrt(zn));
        break;
      }
      dropActive(drop);
      if (iterations >= settings.max_iterations) break;
    }
    if (infeasible) {
      refresh();  // x back to the optimum of the active rows (the dual steps moved it)
      out.status = SolverStatus::Infeasible;
      out.message = "dual active set: row " + std::to_string(rows_[static_cast<std::size_t>(p)].row) +
                    " cannot hold together with the " + std::to_string(active_.size()) + " active rows";
      break;
    }
  }

  priced_rows_ = rows_.size();  // the next solve prices the rows appended after this one first
  // The objective and rows at x from the model read at load (no evaluation of the problem).
  out.iterations = iterations;
  out.x = x_;
  out.objective = f0_ + c_.dot(x_) + 0.5 * x_.dot(H_.selfadjointView<Eigen::Lower>() * x_);
  out.g.resize(m_);
  for (Eigen::Index i = 0; i < m_; ++i) {
    double s = g0_[static_cast<std::size_t>(i)];
    for (Eigen::Index e = row_start_[static_cast<std::size_t>(i)]; e < row_start_[static_cast<std::size_t>(i) + 1]; ++e)
      s += row_values_[static_cast<std::size_t>(e)] * x_[row_columns_[static_cast<std::size_t>(e)]];
    out.g[i] = s;
  }
  out.lambda = Eigen::VectorXd::Zero(m_);
  for (std::size_t j = 0; j < active_.size(); ++j) {
    const Row& r = rows_[static_cast<std::size_t>(active_[j])];
    const double u = u_[static_cast<Eigen::Index>(j)];
    out.lambda[r.row] += r.sign > 0 ? -u : u;
  }
  out.z_lower = Eigen::VectorXd::Zero(n_);
  out.z_upper = Eigen::VectorXd::Zero(n_);
  double violation = 0.0;
  for (Eigen::Index i = 0; i < m_; ++i)
    violation = std::max({violation, gl_[static_cast<std::size_t>(i)] - out.g[i], out.g[i] - gu_[static_cast<std::size_t>(i)]});
  out.max_constraint_violation = violation;
  if (out.status == SolverStatus::Solved && !(out.x.allFinite() && std::isfinite(out.objective))) {
    out.status = SolverStatus::Error;
    out.message += " (but no finite solution)";
  }
  out.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::vector<Eigen::Index> DualActiveSetQp::activeRows() const {
  std::vector<Eigen::Index> rows;
  for (const int k : active_) rows.push_back(rows_[static_cast<std::size_t>(k)].row);
  return rows;
}

}  // namespace contacto::nlp
