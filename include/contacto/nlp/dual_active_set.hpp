#pragma once
/// \file
/// Strictly convex quadratic programs
///
///     min 1/2 x^T H x + c^T x   s.t.   g_l <= C x + g_0 <= g_u     (H positive definite)
///
/// by the dual active-set method of Goldfarb and Idnani (Math. Programming 27, 1983), in
/// range-space form: H is factored ONCE (envelope Cholesky: H is banded), and the active rows N
/// enter only through the Cholesky factor R of S = N^T H^-1 N, updated by one column per added
/// row and by Givens rotations per dropped row. The primal direction H^-1 (a - N r) is one more
/// banded solve (O(n b)) rather than a product with a dense H^-1 N (O(n q)): every row acts on
/// a few columns and H is banded, so the banded solve is the cheaper of the two. The method starts from the unconstrained
/// minimizer and adds violated rows one at a time, keeping the multipliers of the active rows
/// non-negative; every iterate is the optimum of the rows active so far.
///
/// That is exactly the structure of an exchange (cutting-plane) loop: a round's rows are the
/// previous round's plus new cuts, so the previous optimum and active set are a valid start of
/// the next round (the previous rows keep their multipliers, the new ones start at 0) and the
/// solve continues where it stopped. load() takes the map from the previous rows to the new ones.
///
/// The QP is read from an nlp::Problem whose objective is quadratic and whose rows are linear
/// (checked at the first load of a cost: LogicError otherwise), with unbounded variables and no
/// equality rows; or given directly (setCost, appendRows), so that an exchange loop appends each
/// round's new rows to the same QP without assembling a problem per round.
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "contacto/nlp/problem.hpp"
#include "contacto/nlp/solver_results.hpp"

namespace contacto::nlp {

struct QpSettings {
  /// A row whose value is below its bound by more than this, per unit 2-norm of its
  /// coefficients, is violated (in the row's own units: the force problem's rows are newtons over
  /// the reference force).
  double feasibility_tolerance = 1e-9;
  /// A row whose normal lies in the span of the active rows' up to this relative residual
  /// (z^T a <= tolerance * a^T H^-1 a) is treated as dependent on them.
  double dependence_tolerance = 1e-12;
  int max_iterations = 3000;  ///< added plus dropped rows in one solve
};

class DualActiveSetQp {
 public:
  /// Reads the QP of a finalized problem. `previous_rows`: when the problem extends the one
  /// loaded before (same variables and cost, rows added), the new index of every previous row
  /// (-1: gone). The previous active rows that are still present with the same coefficients
  /// and bound keep the solver's state (a warm start); otherwise, or with an empty map, or when
  /// the cost changed, the next solve starts cold. H is refactored only when it changed.
  /// LogicError if the problem is not such a QP (bounded variables, equality rows, a
  /// non-quadratic objective or a nonlinear row at the initial point, H not positive definite).
  void load(Problem& problem, std::span<const Eigen::Index> previous_rows = {});

  /// Solves the loaded QP (continuing from the kept state); the problem is only read (bounds).
  /// Status: Solved; Infeasible when a
  /// violated row cannot be satisfied together with the active ones (the rows are
  /// inconsistent); IterationLimit. x, objective (the problem's), g, lambda (IPOPT's sign
  /// convention: lambda_i <= 0 at an active lower bound, >= 0 at an active upper one), z_lower =
  /// z_upper = 0, max_constraint_violation and the iterations (rows added or dropped) of this solve.
  SolverResults solve(const Problem& problem, const QpSettings& settings);

  /// The QP given directly: the objective 1/2 x^T H x + c^T x + f0 (`lower`: H's lower triangle,
  /// n x n, positive definite: LogicError otherwise) and no rows yet. H is factored once here.
  void setCost(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& c, double f0);
  /// -H^-1 c, the minimizer without rows (setCost or load first).
  const Eigen::VectorXd& unconstrainedMinimizer() const { return x_free_; }
  /// Appends rows  g_i(x) = offset_i + sum_e values[e] x[columns[e]] >= lower_i  (CSR: row i's
  /// entries are start[i] .. start[i+1] - 1 of columns / values, start.size() == rows + 1). The
  /// iterate and the active set are kept: the previous optimum is the optimum of the old rows, so
  /// the next solve continues from it (the new rows start with multiplier 0).
  void appendRows(std::span<const Eigen::Index> start, std::span<const Eigen::Index> columns,
                  std::span<const double> values, std::span<const double> offset, std::span<const double> lower);
  /// Solves over the rows loaded or appended so far (same results as solve(problem, settings)).
  SolverResults solve(const QpSettings& settings);
  /// Rows loaded or appended so far.
  Eigen::Index rowCount() const { return m_; }

  /// Active rows of the last solve (problem row indices), in the order they were added.
  std::vector<Eigen::Index> activeRows() const;
  /// Number of Cholesky factorizations of H so far.
  int factorizations() const { return factorizations_; }
  /// Loads that kept the previous active set (warm starts) so far.
  int warmLoads() const { return warm_loads_; }

 private:
  struct Row {  // a_k^T x >= b_k with a_k = sign * C.row(row)
    Eigen::Index row;
    double sign;
    double b;
    double norm;
  };
  void coldStart();
  double normalDot(int k, const Eigen::VectorXd& v) const;
  // dense += scale a_k; returns a_k's first column (n if none)
  Eigen::Index addNormal(int k, double scale, Eigen::VectorXd& dense) const;
  void appendActive(int k, double multiplier, const Eigen::VectorXd& s, double d);
  // Drops active row `position`; s (if given, q entries with R^T s = y) follows R's rotations.
  void dropActive(Eigen::Index position, double* s = nullptr);
  void refresh();  // x and u from the active set, exactly (removes the updates' drift)
  void factor();   // H_ -> the envelope factor, x_free_ (LogicError if H is not positive definite)
  // v <- H^-1 v by the envelope factor; v's entries before `first` are zero
  void solveH(Eigen::VectorXd& v, Eigen::Index first = 0) const;
  void resizeScratch();

  Eigen::Index n_ = 0, m_ = 0;
  // Jacobian of the rows, compressed by row (appendable): row i's entries are
  // row_start_[i] .. row_start_[i + 1] - 1 of row_columns_ / row_values_.
  std::vector<Eigen::Index> row_start_{0}, row_columns_;
  std::vector<double> row_values_;
  std::vector<double> g0_, gl_, gu_;  // the rows at 0, their bounds
  Eigen::SparseMatrix<double> H_;                    // lower triangle
  Eigen::VectorXd hess_values_;                      // the problem's Hessian entries, as read
  std::vector<MatrixEntry> hess_structure_;
  // H = L L^T in envelope (profile) form, natural ordering: row i of L is stored densely from
  // column env_first_[i] (H's first nonzero in row i) to the diagonal, at env_start_[i]. The
  // Cholesky factor has no fill outside H's envelope, and the force problems' H is banded (a
  // control point acts on neighbouring intervals only), so this is the sparse factor without
  // index arithmetic in the solves (AMD's ordering cost more than the whole factorization:
  // 27 % of the flagship's CPU time, docs/benchmarks.md).
  std::vector<Eigen::Index> env_first_, env_start_;
  std::vector<double> env_L_;
  Eigen::VectorXd c_;       // gradient at 0
  double f0_ = 0.0;         // objective at 0
  Eigen::VectorXd x_free_;  // -H^-1 c
  std::vector<Row> rows_;   // internal rows (each finite side of a problem row)
  std::vector<int> lower_of_, upper_of_;  // problem row -> internal row (-1: none)
  bool have_factor_ = false;
  int factorizations_ = 0, warm_loads_ = 0;

  // State of the method: active internal rows, their multipliers and R (R^T R = S = N^T H^-1 N).
  std::vector<int> active_;
  Eigen::VectorXd u_;
  Eigen::MatrixXd R_;
  std::vector<double> givens_c_, givens_s_;  // the rotations of one drop
  Eigen::VectorXd x_;
  // Scratch (sized at load, grown with the active set).
  Eigen::VectorXd a_dense_, w_, y_, r_, z_, slack_;
  std::vector<int> candidates_;   // internal rows priced every iteration (partial pricing)
  std::vector<double> step_coefficient_;  // per internal row: its part in one added row's primal step (0 else)
  std::vector<int> step_rows_;            // the rows with a nonzero step_coefficient_
  std::size_t priced_rows_ = 0;   // internal rows that a previous solve has priced
};

}  // namespace contacto::nlp
