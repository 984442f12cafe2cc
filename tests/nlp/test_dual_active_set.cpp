// The dual active-set QP solver against closed forms, IPOPT and independently assembled KKT
// conditions; its warm start (rows appended, active set carried) against a cold solve.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Dense>

#include "contacto/core/error.hpp"
#include "contacto/nlp/dual_active_set.hpp"
#include "contacto/nlp/solve.hpp"
#include "test_problems.hpp"

using namespace contacto::nlp;
using namespace contacto::nlp::testing;

namespace {

// 0.5 x^T H x + c^T x (H tridiagonal, SPD) over n free variables, s.t. the rows `rows` (in that
// order) of a fixed random sparse system A x <= b with 8 entries per row.
struct RandomQp {
  Eigen::Index n, m;
  Eigen::VectorXd c, b;
  std::vector<std::vector<std::pair<Eigen::Index, double>>> a;  // per row: (col, value)
  RandomQp(Eigen::Index n_, Eigen::Index m_) : n(n_), m(m_), c(n_), b(m_), a(static_cast<std::size_t>(m_)) {
    std::mt19937 rng(11);
    std::normal_distribution<double> normal;
    std::uniform_int_distribution<Eigen::Index> col(0, n - 1);
    for (auto& v : c) v = 3 * normal(rng);
    for (auto& row : a)
      for (int k = 0; k < 8; ++k) row.emplace_back(col(rng), normal(rng));
    for (auto& v : b) v = 0.5 * normal(rng);
  }
  void build(Problem& p, const std::vector<Eigen::Index>& rows) const {
    std::vector<MatrixEntry> entries;
    std::vector<double> values;
    Eigen::VectorXd upper(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      for (const auto& [j, v] : a[static_cast<std::size_t>(rows[i])]) {
        entries.push_back({static_cast<Eigen::Index>(i), j});
        values.push_back(v);
      }
      upper[static_cast<Eigen::Index>(i)] = b[rows[i]];
    }
    p.addVariableSet(VariableSet("x", Eigen::VectorXd::Constant(n, -kInf), Eigen::VectorXd::Constant(n, kInf),
                                 Eigen::VectorXd::LinSpaced(n, -1, 1)));
    p.addCostTerm(std::make_unique<TridiagonalQuadratic>(c));
    p.addConstraintSet(std::make_unique<SparseInequalities>(
        std::move(entries), Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())),
        upper));
    p.finalize();
  }
};

std::vector<Eigen::Index> allRows(Eigen::Index m) {
  std::vector<Eigen::Index> rows(static_cast<std::size_t>(m));
  for (Eigen::Index i = 0; i < m; ++i) rows[static_cast<std::size_t>(i)] = i;
  return rows;
}

// KKT of min f s.t. g <= u (IPOPT convention: grad f + J^T lambda = 0, lambda >= 0 at an active
// upper bound), assembled from the problem's own evaluations: the largest residual.
double kktResidual(Problem& p, const SolverResults& r) {
  p.setVariables(r.x);
  Eigen::VectorXd grad(p.numVariables()), jac(p.jacobianNonZeros()), g(p.numConstraints());
  p.gradient(grad);
  p.jacobianValues(jac);
  p.constraints(g);
  Eigen::VectorXd stationarity = grad;
  for (std::size_t k = 0; k < p.jacobianStructure().size(); ++k)
    stationarity[p.jacobianStructure()[k].col] +=
        jac[static_cast<Eigen::Index>(k)] * r.lambda[p.jacobianStructure()[k].row];
  double worst = stationarity.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < p.numConstraints(); ++i) {
    const double slack = p.constraintUpper()[i] - g[i];
    worst = std::max({worst, -slack, -r.lambda[i], std::abs(r.lambda[i] * slack)});
  }
  return worst;
}

}  // namespace

TEST(DualActiveSet, ProjectionOntoAHalfSpaceIsTheClosedForm) {
  // min 0.5 |x - p|^2 s.t. a^T x >= beta: x = p + max(0, beta - a^T p) / |a|^2 a, multiplier
  // max(0, beta - a^T p) / |a|^2 (IPOPT's lambda: its negative, a lower bound).
  const Eigen::Vector3d target(1.0, -2.0, 0.5), a(1.0, 2.0, -2.0);
  const double beta = 1.5;
  Problem p;
  const VariableBlock block = p.addVariableSet(VariableSet("x", 3));
  p.addCostTerm(std::make_unique<DistanceCost>(block, target));
  p.addConstraintSet(std::make_unique<LinearConstraint>("half_space", a.transpose(), Eigen::VectorXd::Constant(1, beta),
                                                        Eigen::VectorXd::Constant(1, kInf)));
  p.finalize();
  DualActiveSetQp qp;
  qp.load(p);
  const SolverResults r = qp.solve(p, QpSettings{});
  ASSERT_EQ(r.status, SolverStatus::Solved) << r.message;
  const double t = (beta - a.dot(target)) / a.squaredNorm();
  ASSERT_GT(t, 0.1);  // the target violates the half-space
  EXPECT_LT((r.x - (target + t * a)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(r.lambda[0], -t, 1e-14);
  EXPECT_NEAR(r.objective, 0.5 * t * t * a.squaredNorm(), 1e-14);
  EXPECT_EQ(r.iterations, 1);
}

TEST(DualActiveSet, RandomSparseQpMatchesIpoptAndMeetsKkt) {
  const RandomQp data(400, 200);
  Problem p;
  data.build(p, allRows(data.m));
  DualActiveSetQp qp;
  qp.load(p);
  const SolverResults r = qp.solve(p, QpSettings{});
  ASSERT_EQ(r.status, SolverStatus::Solved) << r.message;
  EXPECT_LT(kktResidual(p, r), 1e-10);
  EXPECT_GT(qp.activeRows().size(), 10u);  // the data make many rows active

  SolverSettings s;
  s.tolerance = 1e-10;
  const SolverResults ipopt = solve(p, s);
  ASSERT_EQ(ipopt.status, SolverStatus::Solved) << ipopt.message;
  EXPECT_NEAR(r.objective, ipopt.objective, 1e-8 * std::abs(ipopt.objective));
  EXPECT_LT((r.x - ipopt.x).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(DualActiveSet, AppendedRowsContinueFromThePreviousActiveSetLikeAColdSolve) {
  const RandomQp data(300, 240);
  // Round 1: every third row; round 2: all rows, the old ones interleaved with the new ones (as
  // an exchange's cut set inserts cuts inside each slot).
  std::vector<Eigen::Index> first;
  for (Eigen::Index i = 0; i < data.m; i += 3) first.push_back(i);
  Problem p1, p2, cold_problem;
  data.build(p1, first);
  data.build(p2, allRows(data.m));
  data.build(cold_problem, allRows(data.m));
  DualActiveSetQp qp;
  qp.load(p1);
  const SolverResults r1 = qp.solve(p1, QpSettings{});
  ASSERT_EQ(r1.status, SolverStatus::Solved) << r1.message;
  ASSERT_GT(qp.activeRows().size(), 3u);
  qp.load(p2, first);  // row i of p1 is row first[i] of p2
  EXPECT_EQ(qp.warmLoads(), 1);
  EXPECT_EQ(qp.factorizations(), 1);  // same cost: H factored once
  const SolverResults r2 = qp.solve(p2, QpSettings{});
  ASSERT_EQ(r2.status, SolverStatus::Solved) << r2.message;
  EXPECT_LT(kktResidual(p2, r2), 1e-10);

  DualActiveSetQp cold;
  cold.load(cold_problem);
  const SolverResults rc = cold.solve(cold_problem, QpSettings{});
  ASSERT_EQ(rc.status, SolverStatus::Solved) << rc.message;
  EXPECT_NEAR(r2.objective, rc.objective, 1e-12 * std::abs(rc.objective));
  EXPECT_LT((r2.x - rc.x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(r2.iterations, rc.iterations);  // the warm round only adds what the new rows need

  // A map that does not match (a row of p1 sent to a different row of p2): cold start, same answer.
  std::vector<Eigen::Index> wrong = first;
  for (auto& i : wrong) i = (i + 1) % data.m;
  qp.load(p1);
  qp.solve(p1, QpSettings{});
  qp.load(p2, wrong);
  EXPECT_EQ(qp.warmLoads(), 1);
  const SolverResults rw = qp.solve(p2, QpSettings{});
  EXPECT_NEAR(rw.objective, rc.objective, 1e-12 * std::abs(rc.objective));
}

TEST(DualActiveSet, RowsAppendedDirectlyGiveTheSolveOfTheAssembledProblem) {
  // The same random QP given directly (setCost, then its rows appended in two batches, as an
  // exchange loop appends a round's new cuts) against a cold solve of the assembled problem.
  const RandomQp data(300, 240);
  Problem assembled;
  data.build(assembled, allRows(data.m));
  DualActiveSetQp reference;
  reference.load(assembled);
  const SolverResults rc = reference.solve(assembled, QpSettings{});
  ASSERT_EQ(rc.status, SolverStatus::Solved) << rc.message;

  // H and c from the problem's own evaluations at 0 (H's lower triangle).
  assembled.setVariables(Eigen::VectorXd::Zero(data.n));
  Eigen::VectorXd hess(assembled.hessianNonZeros()), c(data.n);
  assembled.hessianValues(1.0, Eigen::VectorXd::Zero(data.m), hess);
  assembled.gradient(c);
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t e = 0; e < assembled.hessianStructure().size(); ++e) {
    const MatrixEntry& me = assembled.hessianStructure()[e];
    entries.emplace_back(std::max(me.row, me.col), std::min(me.row, me.col), hess[static_cast<Eigen::Index>(e)]);
  }
  Eigen::SparseMatrix<double> H(data.n, data.n);
  H.setFromTriplets(entries.begin(), entries.end());
  DualActiveSetQp qp;
  qp.setCost(H, c, assembled.objective());
  const Eigen::SparseMatrix<double> full = H.selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd dense_minimizer = -Eigen::MatrixXd(full).ldlt().solve(c);
  EXPECT_LT((qp.unconstrainedMinimizer() - dense_minimizer).cwiseAbs().maxCoeff(), 1e-10);
  // Row i: a_i^T x <= b_i, i.e. g(x) = -a_i^T x >= -b_i.
  auto append = [&](Eigen::Index from, Eigen::Index to) {
    std::vector<Eigen::Index> start{0}, columns;
    std::vector<double> values, offset, lower;
    for (Eigen::Index i = from; i < to; ++i) {
      for (const auto& [j, v] : data.a[static_cast<std::size_t>(i)]) {
        columns.push_back(j);
        values.push_back(-v);
      }
      start.push_back(static_cast<Eigen::Index>(columns.size()));
      offset.push_back(0.0);
      lower.push_back(-data.b[i]);
    }
    qp.appendRows(start, columns, values, offset, lower);
  };
  append(0, data.m / 3);
  const SolverResults r1 = qp.solve(QpSettings{});
  ASSERT_EQ(r1.status, SolverStatus::Solved) << r1.message;
  append(data.m / 3, data.m);
  EXPECT_EQ(qp.rowCount(), data.m);
  const SolverResults r2 = qp.solve(QpSettings{});
  ASSERT_EQ(r2.status, SolverStatus::Solved) << r2.message;
  EXPECT_EQ(qp.factorizations(), 1);
  EXPECT_NEAR(r2.objective, rc.objective, 1e-12 * std::abs(rc.objective));
  EXPECT_LT((r2.x - rc.x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((r2.lambda + rc.lambda).cwiseAbs().maxCoeff(), 1e-8);  // g = -(a^T x): multipliers change sign
  EXPECT_LT((r2.g + rc.g).cwiseAbs().maxCoeff(), 1e-9);
  // (The second solve prices the appended rows first, so it need not take fewer changes than a
  // cold solve that always adds the most violated row: here 128 against 121.)
  EXPECT_LE(r2.max_constraint_violation, 1e-9);
}

TEST(DualActiveSet, InconsistentRowsAreInfeasible) {
  // x_0 + x_1 >= 1 and x_0 + x_1 <= 0 (two rows), and an iteration limit that stops it earlier.
  Problem p;
  const VariableBlock block = p.addVariableSet(VariableSet("x", 2));
  p.addCostTerm(std::make_unique<DistanceCost>(block, Eigen::Vector2d(3.0, -1.0)));
  Eigen::MatrixXd A(2, 2);
  A << 1.0, 1.0, 1.0, 1.0;
  p.addConstraintSet(std::make_unique<LinearConstraint>("rows", A, Eigen::Vector2d(1.0, -kInf),
                                                        Eigen::Vector2d(kInf, 0.0)));
  p.finalize();
  DualActiveSetQp qp;
  qp.load(p);
  const SolverResults r = qp.solve(p, QpSettings{});
  EXPECT_EQ(r.status, SolverStatus::Infeasible) << r.message;
  EXPECT_GT(r.max_constraint_violation, 0.4);  // at best x_0 + x_1 = 1/2, violating both by 1/2
  QpSettings capped;
  capped.max_iterations = 0;
  qp.load(p);
  EXPECT_EQ(qp.solve(p, capped).status, SolverStatus::IterationLimit);
}

TEST(DualActiveSet, RefusesWhatIsNotAStrictlyConvexInequalityQp) {
  {  // bounded variables
    Problem p;
    const VariableBlock block = p.addVariableSet(
        VariableSet("x", Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2), Eigen::VectorXd::Zero(2)));
    p.addCostTerm(std::make_unique<DistanceCost>(block, Eigen::Vector2d(3.0, -1.0)));
    p.finalize();
    DualActiveSetQp qp;
    EXPECT_THROW(qp.load(p), contacto::LogicError);
  }
  {  // an equality row
    Problem p;
    const VariableBlock block = p.addVariableSet(VariableSet("x", 2));
    p.addCostTerm(std::make_unique<DistanceCost>(block, Eigen::Vector2d(3.0, -1.0)));
    p.addConstraintSet(std::make_unique<LinearConstraint>("eq", Eigen::MatrixXd::Ones(1, 2),
                                                          Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1)));
    p.finalize();
    DualActiveSetQp qp;
    EXPECT_THROW(qp.load(p), contacto::LogicError);
  }
  {  // a nonlinear row (HS071's product x0 x1 x2 x3 >= 25) with a positive definite cost
    Problem p;
    const VariableBlock block = p.addVariableSet(VariableSet("x", Eigen::VectorXd::Constant(4, -kInf),
                                                             Eigen::VectorXd::Constant(4, kInf),
                                                             Eigen::Vector4d(1.0, 5.0, 5.0, 1.0)));
    p.addCostTerm(std::make_unique<DistanceCost>(block, Eigen::Vector4d::Zero()));
    p.addConstraintSet(std::make_unique<Hs071Product>());
    p.finalize();
    DualActiveSetQp qp;
    EXPECT_THROW(qp.load(p), contacto::LogicError);
  }
  {  // a semi-definite cost (one variable does not enter it)
    Problem p;
    p.addVariableSet(VariableSet("x", 2));
    const VariableBlock only_first{"x", 0, 1};
    p.addCostTerm(std::make_unique<DistanceCost>(only_first, Eigen::VectorXd::Ones(1)));
    p.finalize();
    DualActiveSetQp qp;
    EXPECT_THROW(qp.load(p), contacto::LogicError);
  }
}

TEST(DualActiveSet, IrregularEnvelopeHessianMeetsDenseKktWithManyDrops) {
  // H with an irregular profile (rows reaching back 0 .. 12 columns, three rows reaching column
  // 0: the envelope factor's general case, not a band) and more rows than the band, appended in
  // two batches; the optimum checked by the KKT conditions assembled densely from H, c and the
  // rows (stationarity H x + c = sum_i lambda_i a_i, lambda >= 0, complementarity), and the
  // unconstrained minimizer by a dense LDL^T. Drops must happen (the dual steps' rotations).
  const Eigen::Index n = 120, m = 100;
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<Eigen::Index> reach(0, 12), column(0, n - 1);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 1; i < n; ++i) {
    const Eigen::Index j = std::max<Eigen::Index>(0, i - reach(rng));
    if (j < i) dense(i, j) = dense(j, i) = normal(rng);
    if (i % 40 == 30) dense(i, 0) = dense(0, i) = normal(rng);
  }
  for (Eigen::Index i = 0; i < n; ++i) dense(i, i) = 0.5 + dense.row(i).cwiseAbs().sum();  // diagonally dominant: SPD
  const Eigen::SparseMatrix<double> lower = dense.triangularView<Eigen::Lower>().toDenseMatrix().sparseView();
  Eigen::VectorXd c(n);
  for (auto& v : c) v = 2 * normal(rng);
  DualActiveSetQp qp;
  qp.setCost(lower, c, 0.0);
  const Eigen::VectorXd x_free = -dense.ldlt().solve(c);
  EXPECT_LT((qp.unconstrainedMinimizer() - x_free).cwiseAbs().maxCoeff(), 1e-12 * (1 + x_free.cwiseAbs().maxCoeff()));

  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, n);  // g_i = A_i x + offset_i >= lower_i
  Eigen::VectorXd offset(m), bound(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (int k = 0; k < 6; ++k) A(i, column(rng)) += normal(rng);
    offset[i] = normal(rng);
    bound[i] = A.row(i).dot(x_free) + offset[i] + 0.3 + normal(rng);  // most violated at x_free
  }
  auto append = [&](Eigen::Index from, Eigen::Index to) {
    std::vector<Eigen::Index> start{0}, columns;
    std::vector<double> values, off, low;
    for (Eigen::Index i = from; i < to; ++i) {
      for (Eigen::Index j = 0; j < n; ++j)
        if (A(i, j) != 0.0) {
          columns.push_back(j);
          values.push_back(A(i, j));
        }
      start.push_back(static_cast<Eigen::Index>(columns.size()));
      off.push_back(offset[i]);
      low.push_back(bound[i]);
    }
    qp.appendRows(start, columns, values, off, low);
  };
  append(0, m / 2);
  const SolverResults r1 = qp.solve(QpSettings{});
  ASSERT_EQ(r1.status, SolverStatus::Solved) << r1.message;
  append(m / 2, m);
  const SolverResults r = qp.solve(QpSettings{});
  ASSERT_EQ(r.status, SolverStatus::Solved) << r.message;
  const Eigen::VectorXd lambda = -r.lambda;  // IPOPT's sign at a lower bound: lambda_i <= 0
  const Eigen::VectorXd slack = A * r.x + offset - bound;
  EXPECT_GT(slack.minCoeff(), -1e-9);
  EXPECT_GT(lambda.minCoeff(), -1e-12);
  EXPECT_LT(lambda.cwiseProduct(slack).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((dense * r.x + c - A.transpose() * lambda).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(r.objective, 0.5 * r.x.dot(dense * r.x) + c.dot(r.x), 1e-12 * (1 + std::abs(r.objective)));
  const auto active = static_cast<int>(qp.activeRows().size());
  EXPECT_GT(active, 20);
  // Changes beyond the active rows are adds and drops in pairs (a row is added before it drops):
  // at least 5 drops (measured: 49 active rows, 27 + 36 changes, 7 drops).
  EXPECT_GE(r1.iterations + r.iterations, active + 10);
}

TEST(DualActiveSet, StoredZerosOutsideTheProfileDoNotEnterTheEnvelopeFactor) {
  // A tridiagonal H given with explicitly stored zeros far left of each row's profile (as a
  // caller's pattern may hold): they must neither widen the envelope nor land in another row's
  // storage. The unconstrained minimizer against a dense LDL^T of H, and one active row against
  // its closed form x = x_free + H^-1 a (b - a^T x_free) / (a^T H^-1 a).
  const Eigen::Index n = 40;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  std::vector<Eigen::Triplet<double>> trip;
  for (Eigen::Index i = 0; i < n; ++i) {
    dense(i, i) = 3.0 + 0.1 * static_cast<double>(i % 7);
    trip.emplace_back(i, i, dense(i, i));
    if (i > 0) {
      dense(i, i - 1) = dense(i - 1, i) = -1.0 + 0.05 * static_cast<double>(i % 5);
      trip.emplace_back(i, i - 1, dense(i, i - 1));
    }
  }
  Eigen::SparseMatrix<double> lower(n, n);
  lower.setFromTriplets(trip.begin(), trip.end());
  for (Eigen::Index i = 5; i < n; i += 3) lower.coeffRef(i, i - 5) = 0.0;  // stored zeros
  ASSERT_GT(lower.nonZeros(), static_cast<Eigen::Index>(trip.size()));
  Eigen::VectorXd c(n);
  for (Eigen::Index i = 0; i < n; ++i) c[i] = std::sin(0.7 * static_cast<double>(i)) - 0.2;
  DualActiveSetQp qp;
  qp.setCost(lower, c, 0.0);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt = dense.ldlt();
  const Eigen::VectorXd x_free = -ldlt.solve(c);
  EXPECT_LT((qp.unconstrainedMinimizer() - x_free).cwiseAbs().maxCoeff(), 1e-13 * (1 + x_free.cwiseAbs().maxCoeff()));
  // One row a^T x >= b violated at x_free: the optimum is its projection in the H metric.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
  a[3] = 1.0;
  a[17] = -2.0;
  a[31] = 0.5;
  const double b = a.dot(x_free) + 1.0;
  const std::vector<Eigen::Index> start{0, 3}, columns{3, 17, 31};
  const std::vector<double> values{1.0, -2.0, 0.5}, offset{0.0}, low{b};
  qp.appendRows(start, columns, values, offset, low);
  const SolverResults r = qp.solve(QpSettings{});
  ASSERT_EQ(r.status, SolverStatus::Solved) << r.message;
  const Eigen::VectorXd Ha = ldlt.solve(a);
  const Eigen::VectorXd x = x_free + Ha * ((b - a.dot(x_free)) / a.dot(Ha));
  EXPECT_LT((r.x - x).cwiseAbs().maxCoeff(), 1e-12 * (1 + x.cwiseAbs().maxCoeff()));
}
