// Clamped B-splines against independent references: the Cox–de Boor recursion written here
// from its definition, finite differences, closed-form polynomials, and optimality conditions
// of the least-squares fit.
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/spline/bspline.hpp"

using contacto::BSpline;
using contacto::InputError;
using contacto::NumericError;

namespace {

/// N_{i,p}(t) straight from the Cox–de Boor definition (0/0 := 0), with the right end t = t1
/// assigned to the last non-empty span so that the basis is a partition of unity on [t0, t1].
double coxDeBoor(const std::vector<double>& U, int i, int p, double t) {
  if (p == 0) {
    if (U[i] <= t && t < U[i + 1]) return 1.0;
    return (t == U.back() && U[i] < U[i + 1] && U[i + 1] == U.back()) ? 1.0 : 0.0;
  }
  double r = 0.0;
  if (U[i + p] > U[i]) r += (t - U[i]) / (U[i + p] - U[i]) * coxDeBoor(U, i, p - 1, t);
  if (U[i + p + 1] > U[i + 1]) r += (U[i + p + 1] - t) / (U[i + p + 1] - U[i + 1]) * coxDeBoor(U, i + 1, p - 1, t);
  return r;
}

Eigen::VectorXd referenceEval(const BSpline& s, double t) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(s.dimension());
  for (int i = 0; i < s.numControlPoints(); ++i) v += coxDeBoor(s.knots(), i, s.degree(), t) * s.controlPoints().col(i);
  return v;
}

/// Non-uniform clamped knots with a double interior knot (when p >= 2).
std::vector<double> irregularKnots(int p) {
  std::vector<double> k(p + 1, -1.0);
  for (double x : {-0.6, -0.45, 0.1, 0.35, 0.8}) k.push_back(x);
  if (p >= 2) k.push_back(0.8);
  k.push_back(1.3);
  k.insert(k.end(), p + 1, 2.0);
  return k;
}

BSpline randomSpline(int p, const std::vector<double>& knots, int d, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const int n = static_cast<int>(knots.size()) - p - 1;
  Eigen::MatrixXd P(d, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < d; ++i) P(i, j) = u(rng);
  return BSpline(p, knots, P);
}

std::vector<double> sampleTimes(const BSpline& s, int count) {
  std::vector<double> t;
  for (int i = 0; i <= count; ++i) t.push_back(s.t0() + (s.t1() - s.t0()) * i / count);
  for (double k : s.breakpoints()) t.push_back(k);
  return t;
}

bool nearKnot(const BSpline& s, double t, double h) {
  for (double k : s.breakpoints())
    if (std::abs(t - k) < 3 * h) return true;
  return false;
}

template <class F>
void expectThrowsWith(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected an exception mentioning '" << needle << "'";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(BSpline, UniformKnotsAndAccessors) {
  const auto k = BSpline::clampedUniformKnots(3, 7, 0.0, 2.0);
  const std::vector<double> expected{0, 0, 0, 0, 0.5, 1.0, 1.5, 2, 2, 2, 2};
  ASSERT_EQ(k.size(), expected.size());
  for (std::size_t i = 0; i < k.size(); ++i) EXPECT_DOUBLE_EQ(k[i], expected[i]);
  const BSpline s(3, k, Eigen::MatrixXd::Random(2, 7));
  EXPECT_EQ(s.degree(), 3);
  EXPECT_EQ(s.numControlPoints(), 7);
  EXPECT_EQ(s.dimension(), 2);
  EXPECT_EQ(s.t0(), 0.0);
  EXPECT_EQ(s.t1(), 2.0);
  EXPECT_EQ(s.breakpoints(), (std::vector<double>{0, 0.5, 1.0, 1.5, 2}));
  EXPECT_EQ(BSpline::clampedUniformKnots(2, 3, -1.0, 1.0), (std::vector<double>{-1, -1, -1, 1, 1, 1}));
  const BSpline irregular = randomSpline(3, irregularKnots(3), 1, 1);
  EXPECT_EQ(irregular.breakpoints(), (std::vector<double>{-1.0, -0.6, -0.45, 0.1, 0.35, 0.8, 1.3, 2.0}));
}

TEST(BSpline, FindSpanBracketsTheTime) {
  for (int p : {1, 2, 3, 5}) {
    const BSpline s = randomSpline(p, irregularKnots(p), 1, 2);
    const auto& U = s.knots();
    for (double t : sampleTimes(s, 97)) {
      const int mu = s.findSpan(t);
      EXPECT_GE(mu, p);
      EXPECT_LE(mu, s.numControlPoints() - 1);
      EXPECT_LT(U[mu], U[mu + 1]) << "span must be non-empty";
      if (t < s.t1()) {
        EXPECT_LE(U[mu], t);
        EXPECT_LT(t, U[mu + 1]);
      } else {
        EXPECT_EQ(mu, s.numControlPoints() - 1);
      }
      EXPECT_EQ(s.firstControlPoint(mu), mu - p);
    }
  }
}

TEST(BSpline, DeBoorAndBasisRowsMatchCoxDeBoorRecursion) {
  for (int p = 0; p <= 6; ++p) {
    for (const auto& knots : {BSpline::clampedUniformKnots(p, p + 6, -1.0, 2.0), irregularKnots(p)}) {
      const BSpline s = randomSpline(p, knots, 3, 10 + p);
      Eigen::VectorXd values, out(3);
      int first = -1;
      for (double t : sampleTimes(s, 61)) {
        const Eigen::VectorXd ref = referenceEval(s, t);
        EXPECT_LT((s.evaluate(t) - ref).cwiseAbs().maxCoeff(), 1e-13) << "p=" << p << " t=" << t;
        s.evaluate(t, 0, out);
        EXPECT_LT((out - ref).cwiseAbs().maxCoeff(), 1e-13) << "p=" << p << " t=" << t;
        s.basisFunctions(t, 0, first, values);
        ASSERT_EQ(values.size(), p + 1);
        for (int i = 0; i < s.numControlPoints(); ++i) {
          const double N = coxDeBoor(s.knots(), i, p, t);
          const double mine = (i >= first && i <= first + p) ? values[i - first] : 0.0;
          EXPECT_NEAR(mine, N, 1e-14) << "p=" << p << " i=" << i << " t=" << t;
        }
        // Partition of unity, non-negativity.
        EXPECT_NEAR(values.sum(), 1.0, 1e-14);
        EXPECT_GE(values.minCoeff(), -1e-15);
      }
    }
  }
}

TEST(BSpline, DerivativesMatchFiniteDifferences) {
  for (int p = 1; p <= 6; ++p) {
    const BSpline s = randomSpline(p, irregularKnots(p), 2, 20 + p);
    const double h = 1e-5;
    Eigen::VectorXd values, vp, vm, out(2);
    int first = 0, fp = 0, fm = 0;
    for (double t : sampleTimes(s, 43)) {
      if (nearKnot(s, t, h)) continue;  // derivatives jump at knots (order >= p - multiplicity + 1)
      for (int r = 1; r <= p; ++r) {
        const Eigen::VectorXd fd = (s.evaluate(t + h, r - 1) - s.evaluate(t - h, r - 1)) / (2 * h);
        const Eigen::VectorXd d = s.evaluate(t, r);
        const double scale = std::max(1.0, d.cwiseAbs().maxCoeff());
        EXPECT_LT((d - fd).cwiseAbs().maxCoeff(), 1e-6 * scale) << "p=" << p << " r=" << r << " t=" << t;
        s.evaluate(t, r, out);
        EXPECT_LT((out - d).cwiseAbs().maxCoeff(), 1e-11 * scale) << "p=" << p << " r=" << r;
        // Basis derivatives vs finite differences of the reference recursion... of the previous order.
        s.basisFunctions(t, r, first, values);
        s.basisFunctions(t + h, r - 1, fp, vp);
        s.basisFunctions(t - h, r - 1, fm, vm);
        ASSERT_EQ(fp, first);
        ASSERT_EQ(fm, first);
        EXPECT_LT((values - (vp - vm) / (2 * h)).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, values.cwiseAbs().maxCoeff()));
        EXPECT_NEAR(values.sum(), 0.0, 1e-9 * std::max(1.0, values.cwiseAbs().maxCoeff()));
      }
      // First-order basis derivatives against the independent recursion.
      s.basisFunctions(t, 1, first, values);
      for (int k = 0; k <= p; ++k) {
        const int i = first + k;
        const double fd = (coxDeBoor(s.knots(), i, p, t + h) - coxDeBoor(s.knots(), i, p, t - h)) / (2 * h);
        EXPECT_NEAR(values[k], fd, 1e-6 * std::max(1.0, std::abs(fd)));
      }
      EXPECT_EQ(s.evaluate(t, p + 1), Eigen::VectorXd::Zero(2));
      s.basisFunctions(t, p + 1, first, values);
      EXPECT_EQ(values, Eigen::VectorXd::Zero(p + 1));
    }
  }
}

TEST(BSpline, ClampedEndsInterpolateEndControlPoints) {
  for (int p : {1, 3, 5}) {
    const BSpline s = randomSpline(p, irregularKnots(p), 3, 30 + p);
    const auto& P = s.controlPoints();
    const auto& U = s.knots();
    const int n = s.numControlPoints();
    EXPECT_LT((s.evaluate(s.t0()) - P.col(0)).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((s.evaluate(s.t1()) - P.col(n - 1)).cwiseAbs().maxCoeff(), 1e-15);
    // End tangents: S'(t0) = p (P1 - P0) / (u_{p+1} - u_1), S'(t1) = p (P_{n-1} - P_{n-2}) / (u_{n+p-1} - u_{n-1}).
    const Eigen::VectorXd d0 = p * (P.col(1) - P.col(0)) / (U[p + 1] - U[1]);
    const Eigen::VectorXd d1 = p * (P.col(n - 1) - P.col(n - 2)) / (U[n + p - 1] - U[n - 1]);
    EXPECT_LT((s.evaluate(s.t0(), 1) - d0).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((s.evaluate(s.t1(), 1) - d1).cwiseAbs().maxCoeff(), 1e-12);
  }
}

namespace {

/// A random polynomial curve of degree deg in R^d: value and derivatives in closed form.
struct PolyCurve {
  Eigen::MatrixXd c;  // d x (deg + 1), column j multiplies t^j
  Eigen::VectorXd operator()(double t, int r = 0) const {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(c.rows());
    for (int j = r; j < c.cols(); ++j) {
      double f = 1.0;
      for (int i = 0; i < r; ++i) f *= (j - i);
      v += c.col(j) * f * std::pow(t, j - r);
    }
    return v;
  }
};

PolyCurve randomPoly(int d, int deg, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PolyCurve q{Eigen::MatrixXd(d, deg + 1)};
  for (int j = 0; j <= deg; ++j)
    for (int i = 0; i < d; ++i) q.c(i, j) = u(rng);
  return q;
}

Eigen::MatrixXd sampleCurve(const std::function<Eigen::VectorXd(double)>& f, const std::vector<double>& times, int d) {
  Eigen::MatrixXd Y(d, times.size());
  for (std::size_t i = 0; i < times.size(); ++i) Y.col(i) = f(times[i]);
  return Y;
}

std::vector<double> linspace(double a, double b, int count) {
  std::vector<double> t(count);
  for (int i = 0; i < count; ++i) t[i] = a + (b - a) * i / (count - 1);
  return t;
}

}  // namespace

TEST(BSpline, FitReproducesPolynomialsUpToTheDegree) {
  for (int p = 1; p <= 5; ++p) {
    for (int deg = 0; deg <= p; ++deg) {
      const PolyCurve q = randomPoly(3, deg, 100 * p + deg);
      const auto times = linspace(-1.0, 2.0, 60);
      const BSpline s = BSpline::fit(p, irregularKnots(p), times, sampleCurve([&](double t) { return q(t); }, times, 3));
      for (double t : linspace(-1.0, 2.0, 37))
        for (int r = 0; r <= p; ++r) {
          // Every piece is the polynomial itself: all derivatives agree, even at the double knot.
          // Rounding of the fitted control points is amplified ~ 1 / (knot spacing) per derivative.
          EXPECT_LT((s.evaluate(t, r) - q(t, r)).cwiseAbs().maxCoeff(), 1e-12 * std::pow(15.0, r))
              << "p=" << p << " deg=" << deg << " r=" << r << " t=" << t;
        }
    }
  }
}

TEST(BSpline, SmoothedFitKeepsPolynomialsOfZeroEnergyAndIsOptimal) {
  const int p = 5;
  const auto knots = BSpline::clampedUniformKnots(p, 12, 0.0, 3.0);
  const auto times = linspace(0.0, 3.0, 40);
  // Degree 2 < s = 3 (jerk): zero smoothing energy, so the fit is still exact.
  const PolyCurve q = randomPoly(2, 2, 5);
  const BSpline s = BSpline::fit(p, knots, times, sampleCurve([&](double t) { return q(t); }, times, 2), 10.0);
  for (double t : linspace(0.0, 3.0, 25)) EXPECT_LT((s.evaluate(t) - q(t)).cwiseAbs().maxCoeff(), 1e-9);

  // Optimality on noisy data: the gradient of the objective (residuals + smoothing * jerk
  // energy, integrated here by composite Simpson per span) vanishes at the fitted control points.
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.1);
  Eigen::MatrixXd Y = sampleCurve([](double t) { return Eigen::Vector2d(std::sin(2 * t), std::cos(3 * t)); }, times, 2);
  for (Eigen::Index i = 0; i < Y.size(); ++i) Y.data()[i] += noise(rng);
  const double lambda = 1e-3;
  const BSpline f = BSpline::fit(p, knots, times, Y, lambda);
  auto objective = [&](const Eigen::MatrixXd& P) {
    const BSpline g(p, knots, P);
    double J = 0.0;
    for (std::size_t i = 0; i < times.size(); ++i) J += (g.evaluate(times[i]) - Y.col(i)).squaredNorm();
    const auto& b = g.breakpoints();
    double E = 0.0;
    for (std::size_t k = 0; k + 1 < b.size(); ++k) {
      const int m = 40;
      const double h = (b[k + 1] - b[k]) / m;
      for (int j = 0; j <= m; ++j) {
        // Evaluate just inside the span so a jerk jump at a knot is taken from the right side.
        const double t = std::clamp(b[k] + j * h, b[k] + 1e-12, b[k + 1] - 1e-12);
        const double wgt = (j == 0 || j == m) ? 1.0 : (j % 2 ? 4.0 : 2.0);
        E += wgt * h / 3.0 * g.evaluate(t, 3).squaredNorm();
      }
    }
    return J + lambda * E;
  };
  const Eigen::MatrixXd P = f.controlPoints();
  const double J0 = objective(P);
  double maxGrad = 0.0;
  for (Eigen::Index i = 0; i < P.size(); ++i) {
    Eigen::MatrixXd Pp = P, Pm = P;
    const double h = 1e-4;
    Pp.data()[i] += h;
    Pm.data()[i] -= h;
    maxGrad = std::max(maxGrad, std::abs(objective(Pp) - objective(Pm)) / (2 * h));
    EXPECT_GT(objective(Pp), J0);  // a strict minimum of a convex quadratic
    EXPECT_GT(objective(Pm), J0);
  }
  EXPECT_LT(maxGrad, 1e-5 * std::max(1.0, J0));

  // More smoothing: less jerk energy, more residual.
  auto jerkEnergy = [&](const BSpline& g) {
    double E = 0.0;
    for (double t : linspace(0.0, 3.0, 301)) E += g.evaluate(t, 3).squaredNorm();
    return E;
  };
  const BSpline f2 = BSpline::fit(p, knots, times, Y, 1e-1);
  EXPECT_LT(jerkEnergy(f2), jerkEnergy(f));
}

TEST(BSpline, SpanPolynomialsReproduceTheSplineAndAllDerivatives) {
  for (int p : {1, 2, 3, 5}) {
    const BSpline s = randomSpline(p, irregularKnots(p), 3, 40 + p);
    const auto& U = s.knots();
    for (int span = p; span < s.numControlPoints(); ++span) {
      if (!(U[span] < U[span + 1])) continue;
      const double a = U[span], b = U[span + 1];
      for (double tc : {0.5 * (a + b), a + 0.2 * (b - a), b + 0.3 * (b - a) /* outside: extension */}) {
        const Eigen::MatrixXd C = s.spanPolynomial(span, tc);  // d x (p+1)
        ASSERT_EQ(C.rows(), 3);
        ASSERT_EQ(C.cols(), p + 1);
        for (double t : linspace(a, b, 9)) {
          // The right end belongs to the next span: evaluate just inside this one.
          const double te = std::min(t, b - 1e-12 * (b - a));
          const double tau = te - tc;
          for (int r = 0; r <= p; ++r) {
            // r-th derivative of sum_j a_j tau^j.
            Eigen::VectorXd v = Eigen::VectorXd::Zero(C.rows());
            for (int j = r; j <= p; ++j) {
              double f = 1.0;
              for (int i = 0; i < r; ++i) f *= (j - i);
              v += C.col(j) * f * std::pow(tau, j - r);
            }
            const Eigen::VectorXd ref = s.evaluate(te, r);
            const double scale = std::max(1.0, ref.cwiseAbs().maxCoeff());
            EXPECT_LT((v - ref).cwiseAbs().maxCoeff(), 1e-8 * scale) << "p=" << p << " span=" << span << " r=" << r;
          }
        }
      }
    }
  }
}

TEST(BSpline, SpanPolynomialMatrixIsTheJacobianWrtControlPoints) {
  const int p = 5, d = 2;
  const BSpline s = randomSpline(p, BSpline::clampedUniformKnots(p, 11, 0.0, 2.0), d, 50);
  const double h = 1e-6;
  for (int span = p; span < s.numControlPoints(); ++span) {
    const double tc = 0.5 * (s.knots()[span] + s.knots()[span + 1]);
    const Eigen::MatrixXd M = s.spanPolynomialMatrix(span, tc);
    ASSERT_EQ(M.rows(), p + 1);
    ASSERT_EQ(M.cols(), p + 1);
    const Eigen::MatrixXd C0 = s.spanPolynomial(span, tc);
    // The no-allocation overloads give the same numbers; wrong sizes are rejected.
    Eigen::MatrixXd Mi(p + 1, p + 1), Ci(d, p + 1);
    s.spanPolynomialMatrix(span, tc, Mi);
    s.spanPolynomial(span, tc, Ci);
    EXPECT_EQ(Mi, M);
    EXPECT_LT((Ci - C0).cwiseAbs().maxCoeff(), 1e-15);
    Eigen::MatrixXd wrongM(p, p + 1), wrongC(d + 1, p + 1);
    EXPECT_THROW(s.spanPolynomialMatrix(span, tc, wrongM), InputError);
    EXPECT_THROW(s.spanPolynomial(span, tc, wrongC), InputError);
    const int first = s.firstControlPoint(span);
    for (int c = 0; c < s.numControlPoints(); ++c)
      for (int r = 0; r < d; ++r) {
        BSpline sp = s, sm = s;
        Eigen::MatrixXd P = s.controlPoints();
        P(r, c) += h;
        sp.setControlPoints(P);
        P(r, c) -= 2 * h;
        sm.setControlPoints(P);
        const Eigen::MatrixXd dC = (sp.spanPolynomial(span, tc) - sm.spanPolynomial(span, tc)) / (2 * h);
        for (int j = 0; j <= p; ++j)
          for (int rr = 0; rr < d; ++rr) {
            const double expected = (rr == r && c >= first && c <= first + p) ? M(j, c - first) : 0.0;
            EXPECT_NEAR(dC(rr, j), expected, 1e-6 * std::max(1.0, std::abs(expected)))
                << "span=" << span << " c=" << c << " j=" << j;
          }
      }
  }
  // Basis rows are the Jacobian of S^{(r)}(t) w.r.t. the control points.
  Eigen::VectorXd values;
  int first = 0;
  const double t = 0.77;
  for (int r = 0; r <= 3; ++r) {
    s.basisFunctions(t, r, first, values);
    for (int c = 0; c < s.numControlPoints(); ++c) {
      BSpline sp = s, sm = s;
      Eigen::MatrixXd P = s.controlPoints();
      P(1, c) += h;
      sp.setControlPoints(P);
      P(1, c) -= 2 * h;
      sm.setControlPoints(P);
      const Eigen::VectorXd dS = (sp.evaluate(t, r) - sm.evaluate(t, r)) / (2 * h);
      const double expected = (c >= first && c <= first + p) ? values[c - first] : 0.0;
      EXPECT_NEAR(dS[1], expected, 1e-6 * std::max(1.0, std::abs(expected))) << "r=" << r << " c=" << c;
      EXPECT_NEAR(dS[0], 0.0, 1e-9);
    }
  }
}

TEST(BSpline, SpanOfInterval) {
  const BSpline s = randomSpline(3, BSpline::clampedUniformKnots(3, 8, 0.0, 1.0), 1, 60);  // knots at 0.2 steps
  EXPECT_EQ(s.spanOfInterval(0.2, 0.4), s.findSpan(0.3));
  EXPECT_EQ(s.spanOfInterval(0.0, 0.2), 3);
  EXPECT_EQ(s.spanOfInterval(0.8, 1.0), s.numControlPoints() - 1);
  expectThrowsWith([&] { s.spanOfInterval(0.3, 0.5); }, "straddles a knot");
  expectThrowsWith([&] { s.spanOfInterval(0.5, 0.3); }, "expected t_a <= t_b");
  EXPECT_THROW(s.spanOfInterval(0.9, 1.2), NumericError);
}

TEST(BSpline, BadInputNamesTheField) {
  const Eigen::MatrixXd P4 = Eigen::MatrixXd::Zero(2, 4);
  expectThrowsWith([&] { BSpline(-1, {0, 1}, Eigen::MatrixXd::Zero(1, 1)); }, "degree = -1");
  expectThrowsWith([&] { BSpline(2, {0, 0, 0, 1, 1}, P4); }, "knots: 5 values");
  expectThrowsWith([&] { BSpline(2, {0, 0, 0, 0.7, 0.5, 1, 1, 1}, Eigen::MatrixXd::Zero(2, 5)); },
                   "knots[4] = 0.5 < knots[3] = 0.69999999999999996: expected non-decreasing");
  expectThrowsWith([&] { BSpline(2, {0, 0, 0.1, 0.5, 1, 1, 1}, P4); }, "knots[2] = 0.10000000000000001: expected a clamped start");
  expectThrowsWith([&] { BSpline(2, {0, 0, 0, 0.5, 0.9, 1, 1}, P4); }, "expected a clamped end");
  expectThrowsWith([&] { BSpline(2, {0, 0, 0, 0, 1, 1, 1}, P4); }, "knots[3] = 0: expected > knots[0]");
  expectThrowsWith([&] { BSpline(2, {0, 0, 0, 1, 1, 1, 1}, P4); }, "multiplicity of the end knot");
  expectThrowsWith([&] { BSpline(2, {0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1}, Eigen::MatrixXd::Zero(2, 6)); },
                   "interior multiplicity 3");
  expectThrowsWith([&] { BSpline(2, {0, 0, 0, NAN, 1, 1, 1}, P4); }, "knots[3] = nan: expected a finite number");
  expectThrowsWith([&] { BSpline(2, {0, 0, 0, 0.5, 1, 1, 1}, Eigen::MatrixXd::Zero(2, 3)); },
                   "control_points: 3 columns, expected #knots - degree - 1 = 4");
  Eigen::MatrixXd bad = P4;
  bad(1, 2) = INFINITY;
  expectThrowsWith([&] { BSpline(2, {0, 0, 0, 0.5, 1, 1, 1}, bad); }, "control_points(1, 2) = inf");
  EXPECT_THROW(BSpline(2, {0, 0, 0, 0.5, 1, 1, 1}, bad), InputError);
  expectThrowsWith([] { BSpline::clampedUniformKnots(3, 3, 0, 1); }, "num_control_points = 3");
  expectThrowsWith([] { BSpline::clampedUniformKnots(3, 5, 1, 1); }, "expected finite t0 < t1");

  BSpline s(2, {0, 0, 0, 0.5, 1, 1, 1}, P4);
  expectThrowsWith([&] { s.setControlPoints(Eigen::MatrixXd::Zero(3, 4)); }, "expected 2 x 4");
  expectThrowsWith([&] { s.evaluate(1.5); }, "outside the domain [0, 1]");
  EXPECT_THROW(s.evaluate(NAN), NumericError);
  EXPECT_THROW(s.evaluate(0.5, -1), InputError);
  Eigen::VectorXd wrong(3);
  expectThrowsWith([&] { s.evaluate(0.5, 0, wrong); }, "expected the dimension 2");
  expectThrowsWith([&] { s.spanPolynomialMatrix(1, 0.5); }, "span = 1: expected a non-empty span index in [degree, n - 1] = [2, 3]");
  expectThrowsWith([&] { s.spanPolynomial(4, 0.5); }, "span = 4");
}

TEST(BSpline, FitRejectsIllPosedProblems) {
  const int p = 3;
  const auto knots = BSpline::clampedUniformKnots(p, 8, 0.0, 1.0);
  auto sample = [](const std::vector<double>& t) { return Eigen::MatrixXd(Eigen::MatrixXd::Ones(1, t.size())); };
  const auto few = linspace(0.0, 1.0, 5);
  expectThrowsWith([&] { BSpline::fit(p, knots, few, sample(few)); }, "5 samples for 8 control points");
  // Enough samples, but all in the first span: the last control points are undetermined.
  const auto clustered = linspace(0.0, 0.15, 20);
  expectThrowsWith([&] { BSpline::fit(p, knots, clustered, sample(clustered)); }, "ill-posed");
  // With a jerk penalty the same data is well posed (the energy links the spans)... unless the
  // data cannot even fix the penalty's null space (quadratics): 2 samples cannot.
  EXPECT_NO_THROW(BSpline::fit(p, knots, clustered, sample(clustered), 1e-3));
  const std::vector<double> two{0.1, 0.2};
  expectThrowsWith([&] { BSpline::fit(p, knots, two, sample(two), 1e-3); }, "ill-posed");
  const auto ok = linspace(0.0, 1.0, 30);
  expectThrowsWith([&] { BSpline::fit(p, knots, ok, Eigen::MatrixXd::Ones(1, 29)); }, "samples has 29 columns");
  auto outside = ok;
  outside[3] = 1.5;
  expectThrowsWith([&] { BSpline::fit(p, knots, outside, sample(ok)); }, "times[3] = 1.5");
  expectThrowsWith([&] { BSpline::fit(p, knots, ok, sample(ok), -1.0); }, "smoothing = -1");
  expectThrowsWith([&] { BSpline::fit(p, knots, ok, sample(ok), 1.0, 4); }, "smoothing_derivative = 4");
  expectThrowsWith([&] { BSpline::fit(p, {0, 0, 1, 1}, ok, sample(ok)); }, "knots: 4 values");
}

// Large fits (more than 200 control points) use the banded Cholesky: a polynomial of the degree
// is reproduced exactly, and samples missing from the last spans are still an ill-posed problem.
TEST(BSpline, BandedFitOfManyControlPointsReproducesPolynomialsAndDetectsIllPosedness) {
  const int p = 5, n = 400;
  const auto knots = BSpline::clampedUniformKnots(p, n, 0.0, 2.0);
  const auto times = linspace(0.0, 2.0, 3001);
  Eigen::MatrixXd Y(2, static_cast<Eigen::Index>(times.size()));
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    Y(0, static_cast<Eigen::Index>(i)) = 1.0 - 2.0 * t + 0.5 * std::pow(t, 5);
    Y(1, static_cast<Eigen::Index>(i)) = std::sin(3.0 * t);
  }
  const BSpline s = BSpline::fit(p, knots, times, Y);
  double err0 = 0, err1 = 0;
  for (const double t : linspace(0.0, 2.0, 7777)) {
    err0 = std::max(err0, std::abs(s.evaluate(t)[0] - (1.0 - 2.0 * t + 0.5 * std::pow(t, 5))));
    err1 = std::max(err1, std::abs(s.evaluate(t)[1] - std::sin(3.0 * t)));
  }
  EXPECT_LE(err0, 1e-10);
  EXPECT_LE(err1, 1e-10);  // sin on 0.005 s spans: the degree-5 fit error is ~1e-15
  const auto clustered = linspace(0.0, 1.5, 3001);
  expectThrowsWith([&] { BSpline::fit(p, knots, clustered, Eigen::MatrixXd::Ones(1, 3001)); }, "ill-posed");
}
