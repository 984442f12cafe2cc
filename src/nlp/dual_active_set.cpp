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

Eigen::Index DualActiveSetQp::addNormal(int k, double scale, Eigen::VectorXd& dense) const {
  const Row& r = rows_[static_cast<std::size_t>(k)];
  const auto row = static_cast<std::size_t>(r.row);
  const double f = r.sign * scale;
  Eigen::Index first = n_;
  for (Eigen::Index e = row_start_[row]; e < row_start_[row + 1]; ++e) {
    const Eigen::Index col = row_columns_[static_cast<std::size_t>(e)];
    dense[col] += f * row_values_[static_cast<std::size_t>(e)];
    first = std::min(first, col);
  }
  return first;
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
  // H = L L^T in envelope form (row-oriented: L's row i from column env_first_[i], where H's row i
  // starts; no fill outside the envelope).
  const Eigen::Index n = H_.rows();
  env_first_.resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) env_first_[static_cast<std::size_t>(i)] = i;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(H_, j); it; ++it)
      if (it.row() > j && it.value() != 0.0)
        env_first_[static_cast<std::size_t>(it.row())] = std::min(env_first_[static_cast<std::size_t>(it.row())], j);
  env_start_.resize(static_cast<std::size_t>(n) + 1);
  env_start_[0] = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    env_start_[static_cast<std::size_t>(i) + 1] = env_start_[static_cast<std::size_t>(i)] + i - env_first_[static_cast<std::size_t>(i)] + 1;
  env_L_.assign(static_cast<std::size_t>(env_start_.back()), 0.0);
  // The same entries as the envelope above: a stored zero left of row i's first nonzero (H from
  // setCost() may keep explicit zeros, or setFromTriplets may cancel entries) has no slot in row i
  // and would be added at an offset into row i - 1's storage.
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(H_, j); it; ++it)
      if (it.row() == j || (it.row() > j && it.value() != 0.0)) {
        const auto i = static_cast<std::size_t>(it.row());
        env_L_[static_cast<std::size_t>(env_start_[i] + j - env_first_[i])] += it.value();
      }
  using Map = Eigen::Map<const Eigen::VectorXd>;
  have_factor_ = true;
  for (Eigen::Index i = 0; i < n && have_factor_; ++i) {
    const Eigen::Index fi = env_first_[static_cast<std::size_t>(i)];
    double* Li = env_L_.data() + env_start_[static_cast<std::size_t>(i)] - fi;  // Li[k] = L(i, k)
    for (Eigen::Index j = fi; j < i; ++j) {
      const Eigen::Index fj = env_first_[static_cast<std::size_t>(j)];
      const double* Lj = env_L_.data() + env_start_[static_cast<std::size_t>(j)] - fj;
      const Eigen::Index k0 = std::max(fi, fj);
      Li[j] = (Li[j] - Map(Li + k0, j - k0).dot(Map(Lj + k0, j - k0))) / Lj[j];
    }
    const double d = Li[i] - Map(Li + fi, i - fi).squaredNorm();
    have_factor_ = d > 0.0 && std::isfinite(d);
    Li[i] = std::sqrt(d);
  }
  ++factorizations_;
  if (!have_factor_) throw LogicError("DualActiveSetQp: the objective's Hessian is not positive definite");
  x_free_ = -c_;
  solveH(x_free_);
}

void DualActiveSetQp::solveH(Eigen::VectorXd& v, Eigen::Index first) const {
  const Eigen::Index n = v.size();
  using Map = Eigen::Map<const Eigen::VectorXd>;
  for (Eigen::Index i = std::max<Eigen::Index>(first, 0); i < n; ++i) {  // L y = v (y = 0 before `first`)
    const Eigen::Index fi = env_first_[static_cast<std::size_t>(i)];
    const double* Li = env_L_.data() + env_start_[static_cast<std::size_t>(i)] - fi;
    v[i] = (v[i] - Map(Li + fi, i - fi).dot(v.segment(fi, i - fi))) / Li[i];
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {  // L^T x = y, by columns of L^T (rows of L)
    const Eigen::Index fi = env_first_[static_cast<std::size_t>(i)];
    const double* Li = env_L_.data() + env_start_[static_cast<std::size_t>(i)] - fi;
    v[i] /= Li[i];
    v.segment(fi, i - fi) -= v[i] * Map(Li + fi, i - fi);
  }
}

void DualActiveSetQp::resizeScratch() {
  step_coefficient_.resize(rows_.size(), 0.0);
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

void DualActiveSetQp::appendActive(int k, double multiplier, const Eigen::VectorXd& s, double d) {
  const Eigen::Index q = static_cast<Eigen::Index>(active_.size());
  if (q == R_.cols()) {  // grows by doubling: no allocation in most rounds
    const Eigen::Index capacity = std::max<Eigen::Index>(2 * q, 32);
    R_.conservativeResize(capacity, capacity);
    y_.conservativeResize(capacity);
    r_.conservativeResize(capacity);
  }
  R_.col(q).head(q) = s.head(q);
  R_(q, q) = d;
  active_.push_back(k);
  u_.conservativeResize(q + 1);
  u_[q] = multiplier;
}

void DualActiveSetQp::dropActive(Eigen::Index position, double* s) {
  const Eigen::Index q = static_cast<Eigen::Index>(active_.size());
  for (Eigen::Index j = position; j + 1 < q; ++j) u_[j] = u_[j + 1];
  // R without column `position` is upper Hessenberg from there: rotations G_j of rows j, j + 1
  // zero the subdiagonal (R^T R = S is unchanged by an orthogonal transformation from the left).
  // Column by column (each column of the column-major R is contiguous; the rotation by rows
  // strode across q columns per rotation and was 37 % of the 20 s sway's CPU time): the new
  // column `col` is the old column col + 1, rotated by G_position .. G_col-1, then defines G_col.
  // Same arithmetic, element by element, as applying each rotation to all columns in turn.
  if (static_cast<Eigen::Index>(givens_c_.size()) < q) {
    givens_c_.resize(static_cast<std::size_t>(R_.cols()));
    givens_s_.resize(static_cast<std::size_t>(R_.cols()));
  }
  // Four columns at a time: the rotations G_position .. G_c0-1 reach them in turn, and the four
  // independent dependency chains interleave (one column's chain is latency-bound).
  constexpr Eigen::Index kBlock = 4;
  const Eigen::Index end = q - 1;  // the new R's columns position .. q - 2 change
  for (Eigen::Index c0 = position; c0 < end; c0 += kBlock) {
    const Eigen::Index width = std::min(kBlock, end - c0);
    double* c[kBlock];
    for (Eigen::Index b = 0; b < width; ++b) {
      c[b] = &R_(0, c0 + b);
      const double* next = &R_(0, c0 + b + 1);
      std::copy(next, next + c0 + b + 2, c[b]);
    }
    for (Eigen::Index j = position; j < c0; ++j) {
      const double cs = givens_c_[static_cast<std::size_t>(j)], sn = givens_s_[static_cast<std::size_t>(j)];
      for (Eigen::Index b = 0; b < width; ++b) {
        const double p = c[b][j], r = c[b][j + 1];
        c[b][j] = cs * p + sn * r;
        c[b][j + 1] = -sn * p + cs * r;
      }
    }
    for (Eigen::Index b = 0; b < width; ++b) {
      const Eigen::Index col = c0 + b;
      double* cc = c[b];
      for (Eigen::Index j = c0; j < col; ++j) {
        const double cs = givens_c_[static_cast<std::size_t>(j)], sn = givens_s_[static_cast<std::size_t>(j)];
        const double p = cc[j], r = cc[j + 1];
        cc[j] = cs * p + sn * r;
        cc[j + 1] = -sn * p + cs * r;
      }
      const double a = cc[col], bb = cc[col + 1];
      const double rho = std::sqrt(a * a + bb * bb);  // R's entries are moderate: no overflow guard needed
      double cs = 1.0, sn = 0.0;
      if (rho != 0.0) {
        cs = a / rho;
        sn = bb / rho;
        cc[col] = cs * a + sn * bb;
        cc[col + 1] = 0.0;
      }
      givens_c_[static_cast<std::size_t>(col)] = cs;
      givens_s_[static_cast<std::size_t>(col)] = sn;
      if (s != nullptr) {
        const double p = s[col], r = s[col + 1];
        s[col] = cs * p + sn * r;
        s[col + 1] = -sn * p + cs * r;
      }
    }
  }
  // Why s may follow: R^T s = y, and dropping y's entry `position` leaves R~^T s = y' for
  // R~ = R without that column; G R~ = [R'; 0] (G the rotations) gives R'^T (G s).head(q - 1) = y'.
  active_.erase(active_.begin() + position);
  u_.conservativeResize(q - 1);
}

void DualActiveSetQp::refresh() {
  const Eigen::Index q = static_cast<Eigen::Index>(active_.size());
  if (q == 0) {
    x_ = x_free_;
    return;
  }
  // N^T (x_free + H^-1 N u) = b_A  <=>  S u = b_A - N^T x_free.
  Eigen::Ref<Eigen::VectorXd> u = y_.head(q);
  for (Eigen::Index j = 0; j < q; ++j) {
    const int k = active_[static_cast<std::size_t>(j)];
    u[j] = rows_[static_cast<std::size_t>(k)].b - normalDot(k, x_free_);
  }
  const auto R = R_.topLeftCorner(q, q);
  R.triangularView<Eigen::Upper>().transpose().solveInPlace(u);
  R.triangularView<Eigen::Upper>().solveInPlace(u);
  u_ = u;
  x_.setZero();  // x = x_free + H^-1 N u
  for (Eigen::Index j = 0; j < q; ++j) addNormal(active_[static_cast<std::size_t>(j)], u_[j], x_);
  solveH(x_);
  x_ += x_free_;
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

    // Add row p: w = H^-1 a_p, s = R^-T N^T w, dual direction r = S^-1 N^T w = R^-1 s, primal
    // direction z = H^-1 (a_p - N r) with a_p^T z = a_p^T w - s^T s (the Schur complement of S
    // in the active set with p: also R's new diagonal squared). The primal steps of the partial
    // (dropping) steps and the full one are summed in their right-hand sides and solved once
    // (one banded solve per added row, O(n b); the product with a dense H^-1 N was O(n q)).
    w_.setZero();
    const Eigen::Index first_p = addNormal(p, 1.0, w_);
    solveH(w_, first_p);
    const double aw = normalDot(p, w_);
    double slack_p = normalDot(p, x_) - rows_[static_cast<std::size_t>(p)].b;  // a_p^T x - b_p, tracked
    double u_p = 0.0;
    bool infeasible = false, moved = false;
    double step_p = 0.0;  // the summed primal steps' right-hand side: step_p a_p + sum_k coefficient_k a_k
    z_.setZero();
    Eigen::Index q = static_cast<Eigen::Index>(active_.size());
    if (y_.size() < q + 1) {
      y_.conservativeResize(q + 1);
      r_.conservativeResize(q + 1);
    }
    for (Eigen::Index j = 0; j < q; ++j) y_[j] = normalDot(active_[static_cast<std::size_t>(j)], w_);
    R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().transpose().solveInPlace(y_.head(q));  // s
    for (;;) {
      q = static_cast<Eigen::Index>(active_.size());
      Eigen::Ref<Eigen::VectorXd> s = y_.head(q);
      Eigen::Ref<Eigen::VectorXd> r = r_.head(q);
      r = s;
      R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(r);  // r = S^-1 N^T w
      const double zn = aw - s.squaredNorm();
      const bool dependent = !(zn > settings.dependence_tolerance * aw);
      // Largest dual step that keeps the active multipliers >= 0 (row `drop` reaches 0).
      double t_dual = kInf;
      Eigen::Index drop = -1;
      for (Eigen::Index j = 0; j < q; ++j)
        if (r[j] > 0.0 && u_[j] / r[j] < t_dual) {
          t_dual = u_[j] / r[j];
          drop = j;
        }
      const double t_primal = dependent ? kInf : -slack_p / zn;
      const double t = std::min(t_dual, t_primal);
      if (!std::isfinite(t)) {
        infeasible = true;
        break;
      }
      ++iterations;
      if (q > 0) u_.head(q) -= t * r;
      u_p += t;
      if (!dependent) {  // x += t z: its right-hand side t (a_p - N r), summed per row
        slack_p += t * zn;
        step_p += t;
        for (Eigen::Index j = 0; j < q; ++j) {
          const auto k = static_cast<std::size_t>(active_[static_cast<std::size_t>(j)]);
          if (step_coefficient_[k] == 0.0) step_rows_.push_back(static_cast<int>(k));
          step_coefficient_[k] -= t * r[j];
        }
        moved = true;
      }
      if (t_primal <= t_dual) {
        appendActive(p, u_p, y_, std::sqrt(zn));
        break;
      }
      dropActive(drop, y_.data());  // s follows R's rotations (no new N^T w, no new R^-T solve)
      if (iterations >= settings.max_iterations) break;
    }
    if (moved) {
      Eigen::Index first_step = addNormal(p, step_p, z_);
      for (const int k : step_rows_) {
        first_step = std::min(first_step, addNormal(k, step_coefficient_[static_cast<std::size_t>(k)], z_));
        step_coefficient_[static_cast<std::size_t>(k)] = 0.0;
      }
      step_rows_.clear();
      solveH(z_, first_step);
      x_ += z_;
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
