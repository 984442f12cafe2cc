// Constraint formulations against finite differences, dense sampling and each other, on random
// coefficient maps coef(x) that are quadratic in x (so dcoef/dx and d^2coef/dx^2 are known).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/constraints/continuous_critical.hpp"
#include "contacto/constraints/continuous_min.hpp"
#include "contacto/constraints/formulation.hpp"
#include "contacto/constraints/hull.hpp"
#include "contacto/constraints/sampled.hpp"
#include "contacto/core/error.hpp"
#include "contacto/poly/bernstein.hpp"
#include "contacto/poly/interval_minimum.hpp"
#include "testing/finite_difference.hpp"
#include "testing/allocation_counter.hpp"

namespace cc = contacto::constraints;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// coef_j(x) = A_j + B_j . x + x^T C_j x, scaled by h^-j so that every term matters on [-h, h].
struct CoefMap {
  int K, m;
  std::vector<double> A;
  std::vector<VectorXd> B;
  std::vector<MatrixXd> C;
  CoefMap(int K_, int m_, double h, std::mt19937& rng) : K(K_), m(m_) {
    std::normal_distribution<double> N(0.0, 1.0);
    for (int j = 0; j <= K; ++j) {
      const double s = std::pow(h, -j) / std::tgamma(j + 1.0) * 2.0;
      A.push_back(N(rng) * s + (j == 0 ? 0.5 : 0.0));
      VectorXd b(m);
      for (auto& v : b) v = 0.5 * N(rng) * s;
      B.push_back(b);
      MatrixXd c(m, m);
      for (int i = 0; i < c.size(); ++i) c.data()[i] = 0.2 * N(rng) * s;
      C.push_back(c);
    }
  }
  std::vector<double> coef(const VectorXd& x) const {
    std::vector<double> c(K + 1);
    for (int j = 0; j <= K; ++j) c[j] = A[j] + B[j].dot(x) + x.dot(C[j] * x);
    return c;
  }
  MatrixXd jac(const VectorXd& x) const {
    MatrixXd J(K + 1, m);
    for (int j = 0; j <= K; ++j) J.row(j) = (B[j] + (C[j] + C[j].transpose()) * x).transpose();
    return J;
  }
};

double powerSum(const std::vector<double>& c, double t) {
  double s = 0.0, p = 1.0;
  for (double v : c) {
    s += v * p;
    p *= t;
  }
  return s;
}

std::vector<std::unique_ptr<cc::IntervalFormulation>> allFormulations(int K) {
  std::vector<std::unique_ptr<cc::IntervalFormulation>> f;
  f.push_back(std::make_unique<cc::ContinuousMin>(K));
  f.push_back(std::make_unique<cc::ContinuousCritical>(K));
  f.push_back(std::make_unique<cc::Sampled>(K, 7));
  f.push_back(std::make_unique<cc::Hull>(K));
  return f;
}

struct Eval {
  VectorXd values;
  MatrixXd jac;
  VectorXd points;
  MatrixXd weights;
};

Eval run(const cc::IntervalFormulation& f, cc::IntervalWeights& w, const CoefMap& map, const VectorXd& x, double a,
         double b) {
  const int nc = f.constraintsPerInterval();
  Eval e{VectorXd(nc), MatrixXd(nc, map.m), VectorXd(), MatrixXd()};
  std::vector<double> jac(nc * map.m);
  const auto c = map.coef(x);
  const MatrixXd dc = map.jac(x);
  f.evaluate(a, b, c, dc, std::span<double>(e.values.data(), nc), jac, w);
  for (int r = 0; r < nc; ++r)
    for (int k = 0; k < map.m; ++k) e.jac(r, k) = jac[r * map.m + k];
  e.points = w.points;
  e.weights = w.value;
  return e;
}

}  // namespace

// Jacobian rows of every formulation vs central differences of the values, K in {3, 5, 7}, on
// centred and off-centre intervals. Trials where an evaluation point jumps within the FD stencil
// (a switch: another minimum takes over, a critical point enters, a complex pair turns real) are
// skipped and counted; they must stay rare.
TEST(Formulations, JacobianRowsMatchFiniteDifferences) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> H(0.05, 0.5), U(-1.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  int checked = 0, skipped = 0, complexSlots = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int K = 3 + 2 * (trial % 3);
    const double h = H(rng);
    const double a = (trial % 2) ? -h : U(rng), b = a + 2.0 * h;
    const CoefMap map(K, 4, h, rng);
    VectorXd x(4);
    for (auto& v : x) v = N(rng);
    for (const auto& f : allFormulations(K)) {
      auto w = f->makeWeights();
      const Eval e = run(*f, w, map, x, a, b);
      const double step = 1e-6;
      bool jumped = false;
      for (int k = 0; k < 4 && !jumped; ++k)
        for (double sgn : {-1.0, 1.0}) {
          VectorXd xs = x;
          xs[k] += sgn * step;
          const Eval es = run(*f, w, map, xs, a, b);
          for (int r = 0; r < e.points.size(); ++r)
            if (std::isfinite(e.points[r]) && std::abs(es.points[r] - e.points[r]) > 1e-4 * (b - a)) jumped = true;
        }
      if (jumped) {
        ++skipped;
        continue;
      }
      if (f->kind() == contacto::ConstraintFormulation::ContinuousCritical)
        complexSlots += static_cast<int>(((w.gradient - w.value).rowwise().norm().array() > 0).count());
      const MatrixXd fd = contacto::testing::centralJacobian(
          [&](const VectorXd& xx) { return run(*f, w, map, xx, a, b).values; }, x, step);
      const double scale = 1.0 + fd.cwiseAbs().maxCoeff();
      EXPECT_LE((e.jac - fd).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << contacto::toString(f->kind()) << " K=" << K << " trial " << trial << "\nanalytic\n" << e.jac << "\nfd\n" << fd;
      ++checked;
    }
  }
  EXPECT_LE(skipped, checked / 10) << "too many switching cases";
  EXPECT_GT(complexSlots, 20) << "complex-root slots must be exercised";
  RecordProperty("checked", checked);
  RecordProperty("skipped", skipped);
}

// On random cases: hull bound <= true (dense) minimum <= sampled minimum; continuous-min's value is
// the dense minimum (within the sampling error); continuous-critical contains it.
TEST(Formulations, HullBelowTrueMinimumBelowSamplesAndCriticalContainsMin) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> H(0.05, 0.5);
  std::normal_distribution<double> N(0.0, 1.0);
  const int K = 5;
  cc::ContinuousMin fmin(K);
  cc::ContinuousCritical fcrit(K);
  cc::Sampled fs(K, 11);
  cc::Hull fh(K);
  auto wmin = fmin.makeWeights(), wcrit = fcrit.makeWeights(), ws = fs.makeWeights(), wh = fh.makeWeights();
  for (int trial = 0; trial < 1000; ++trial) {
    const double h = H(rng), a = -h, b = h;
    const CoefMap map(K, 3, h, rng);
    VectorXd x(3);
    for (auto& v : x) v = N(rng);
    const auto c = map.coef(x);
    double dense = std::numeric_limits<double>::infinity(), scale = 0.0, curvature = 0.0;
    for (int s = 0; s <= 20000; ++s) dense = std::min(dense, powerSum(c, a + (b - a) * s / 20000.0));
    for (int j = 0; j <= K; ++j) {
      scale += std::abs(c[j]) * std::pow(h, j);
      if (j >= 2) curvature += j * (j - 1) * std::abs(c[j]) * std::pow(h, j - 2);
    }
    const double tol = 1e-12 * scale, sampling = curvature * std::pow((b - a) / 20000.0, 2) / 8.0;
    double vmin, vcrit[K + 1], vs[11], vh[K + 1];
    fmin.evaluateValues(a, b, c, std::span<double>(&vmin, 1), wmin);
    fcrit.evaluateValues(a, b, c, vcrit, wcrit);
    fs.evaluateValues(a, b, c, vs, ws);
    fh.evaluateValues(a, b, c, vh, wh);
    const double hullBound = *std::min_element(vh, vh + K + 1);
    const double sampledMin = *std::min_element(vs, vs + 11);
    EXPECT_LE(hullBound, dense + tol) << trial;
    EXPECT_LE(dense, sampledMin + tol) << trial;
    EXPECT_LE(vmin, dense + tol) << trial;
    EXPECT_GE(vmin, dense - sampling - tol) << trial;
    EXPECT_LE(vmin, sampledMin + tol) << trial;
    EXPECT_NEAR(*std::min_element(vcrit, vcrit + K + 1), vmin, tol) << trial;
    // Values agree with independent evaluations at their points.
    EXPECT_NEAR(vmin, powerSum(c, wmin.points[0]), tol);
    for (int r = 0; r < 11; ++r) EXPECT_NEAR(vs[r], powerSum(c, a + (b - a) * r / 10.0), tol);
    std::vector<double> beta(K + 1);
    contacto::poly::bernsteinCoefficients(c, a, b, beta);
    for (int k = 0; k <= K; ++k) EXPECT_NEAR(vh[k], beta[k], tol);
    for (int r = 0; r <= K; ++r) {
      EXPECT_GE(wcrit.points[r], a);
      EXPECT_LE(wcrit.points[r], b);
    }
  }
}

// Hessian weights: for sampled, hull (and end-point constraints) the Hessian of constraint r is
// exactly sum_j W(r, j) d^2 coef_j / dx^2; compared with central differences of the Jacobian.
TEST(Formulations, ValueWeightsGiveTheHessianOfLinearFormulations) {
  std::mt19937 rng(23);
  std::normal_distribution<double> N(0.0, 1.0);
  const int K = 5, m = 3;
  for (int trial = 0; trial < 50; ++trial) {
    const double a = -0.1, b = 0.1;
    const CoefMap map(K, m, 0.1, rng);
    VectorXd x(m);
    for (auto& v : x) v = N(rng);
    for (const auto& f : allFormulations(K)) {
      if (f->kind() != contacto::ConstraintFormulation::Sampled && f->kind() != contacto::ConstraintFormulation::Hull) continue;
      auto w = f->makeWeights();
      const Eval e = run(*f, w, map, x, a, b);
      for (int r = 0; r < f->constraintsPerInterval(); ++r) {
        MatrixXd H = MatrixXd::Zero(m, m);
        for (int j = 0; j <= K; ++j) H += e.weights(r, j) * (map.C[j] + map.C[j].transpose());
        const MatrixXd fd = contacto::testing::centralJacobian(
            [&](const VectorXd& xx) -> VectorXd { return run(*f, w, map, xx, a, b).jac.row(r).transpose(); }, x,
            1e-5);
        EXPECT_LE((H - fd).cwiseAbs().maxCoeff(), 1e-6 * (1 + fd.cwiseAbs().maxCoeff())) << contacto::toString(f->kind());
      }
    }
  }
}

// Counts and structure do not depend on x; every value and Jacobian entry is written, nothing more.
TEST(Formulations, CountAndStructureAreFixed) {
  std::mt19937 rng(24);
  std::normal_distribution<double> N(0.0, 1.0);
  const int K = 5, m = 4;
  const std::vector<int> columns{7, 3, 12, 40};
  const int expected[] = {1, K + 1, 7, K + 1};
  const auto fs = allFormulations(K);
  for (std::size_t i = 0; i < fs.size(); ++i) {
    const auto& f = *fs[i];
    ASSERT_EQ(f.constraintsPerInterval(), expected[i]);
    const int nc = f.constraintsPerInterval();
    std::vector<int> rows(nc * m), cols(nc * m);
    f.jacobianStructure(10, columns, rows, cols);
    for (int r = 0; r < nc; ++r)
      for (int k = 0; k < m; ++k) {
        EXPECT_EQ(rows[r * m + k], 10 + r);
        EXPECT_EQ(cols[r * m + k], columns[k]);
      }
    auto w = f.makeWeights();
    for (int trial = 0; trial < 200; ++trial) {
      const CoefMap map(K, m, 0.1, rng);
      VectorXd x(m);
      for (auto& v : x) v = N(rng);
      std::vector<double> values(nc + 1, std::nan("")), jac(nc * m + 1, std::nan(""));
      values[nc] = jac[nc * m] = 12345.0;  // sentinels
      f.evaluate(-0.1, 0.1, map.coef(x), map.jac(x), values, jac, w);
      EXPECT_EQ(f.constraintsPerInterval(), nc);
      for (int r = 0; r < nc; ++r) EXPECT_TRUE(std::isfinite(values[r]));
      for (int k = 0; k < nc * m; ++k) EXPECT_TRUE(std::isfinite(jac[k]));
      EXPECT_EQ(values[nc], 12345.0);
      EXPECT_EQ(jac[nc * m], 12345.0);
    }
  }
}

TEST(Formulations, BadInputThrowsWithClearMessages) {
  auto expectMessage = [](auto&& fn, const std::string& part) {
    try {
      fn();
      FAIL() << "expected an exception containing '" << part << "'";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  const int K = 5;
  std::vector<double> c{1, 2, 3, 4, 5, 6}, values(8), jac(8 * 2);
  MatrixXd dc = MatrixXd::Ones(K + 1, 2);
  for (const auto& f : allFormulations(K)) {
    auto w = f->makeWeights();
    EXPECT_NO_THROW(f->evaluate(-0.1, 0.1, c, dc, values, jac, w));
    auto bad = c;
    bad[2] = std::nan("");
    expectMessage([&] { f->evaluate(-0.1, 0.1, bad, dc, values, jac, w); }, "Taylor coefficients of g: coefficient 2 is nan");
    bad[2] = std::numeric_limits<double>::infinity();
    expectMessage([&] { f->evaluateValues(-0.1, 0.1, bad, values, w); }, "coefficient 2 is inf");
    MatrixXd bdc = dc;
    bdc(3, 1) = -std::numeric_limits<double>::infinity();
    expectMessage([&] { f->evaluate(-0.1, 0.1, c, bdc, values, jac, w); },
                  "Jacobian of the Taylor coefficients: non-finite entry (3, 1)");
    bdc(3, 1) = std::nan("");
    expectMessage([&] { f->evaluate(-0.1, 0.1, c, bdc, values, jac, w); }, "non-finite entry (3, 1)");
    expectMessage([&] { f->evaluate(0.1, -0.1, c, dc, values, jac, w); }, "empty or reversed interval");
    expectMessage([&] { f->evaluate(0.1, 0.1, c, dc, values, jac, w); }, "expected a < b");
    expectMessage([&] { f->evaluate(std::nan(""), 0.1, c, dc, values, jac, w); }, "non-finite end");
    expectMessage([&] { f->evaluate(-0.1, 0.1, std::vector<double>{1, 2, 3}, dc, values, jac, w); },
                  "3 Taylor coefficients given, expected K + 1 = 6");
    expectMessage([&] { f->evaluate(-0.1, 0.1, c, MatrixXd::Ones(4, 2), values, jac, w); }, "expected K + 1 = 6");
  }
  expectMessage([] { cc::makeFormulation({contacto::ConstraintFormulation::Hull, 0, 5}); }, "Taylor order K = 0");
  expectMessage([] { cc::makeFormulation({contacto::ConstraintFormulation::Sampled, 5, 0}); }, "S = 0");
  expectMessage([] { contacto::parseFormulation("minimum"); }, "'minimum': expected one of continuous-min");
  EXPECT_EQ(contacto::parseFormulation("continuous-critical"), contacto::ConstraintFormulation::ContinuousCritical);
  EXPECT_THROW(cc::Sampled(5, std::vector<double>{0.0, 1.5}), contacto::InputError);
}

// Hessian at interior critical points (formulation.hpp, Hessian caveat): sum_j W(r, j) d^2coef_j
// plus addCriticalPointHessianTerm() must equal central differences of the Jacobian row, for
// continuous-min's interior argmin and continuous-critical's real critical slots (minima and
// maxima); end-point rows get no term and W alone must match. W alone must visibly miss at
// interior points (else the test would not show that the term is needed).
TEST(Formulations, CriticalPointTermCompletesTheHessian) {
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> H(0.05, 0.5), U(-1.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  const int m = 4;
  int interior = 0, ends = 0, skipped = 0, missedWithoutTerm = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int K = 3 + 2 * (trial % 3);
    const double h = H(rng);
    const double a = (trial % 2) ? -h : U(rng), b = a + 2.0 * h;
    const CoefMap map(K, m, h, rng);
    VectorXd x(m);
    for (auto& v : x) v = N(rng);
    cc::ContinuousMin fmin(K);
    cc::ContinuousCritical fcrit(K);
    for (const cc::IntervalFormulation* f : {static_cast<const cc::IntervalFormulation*>(&fmin),
                                             static_cast<const cc::IntervalFormulation*>(&fcrit)}) {
      auto w = f->makeWeights();
      const Eval e = run(*f, w, map, x, a, b);
      const cc::IntervalWeights w0 = w;  // weights at x (run() below overwrites w)
      const auto c = map.coef(x);
      const MatrixXd dc = map.jac(x);
      const double step = 1e-5;
      double scale = 0.0;
      for (int j = 0; j <= K; ++j) scale += std::abs(c[j]) * std::pow(h, j);
      for (int r = 0; r < f->constraintsPerInterval(); ++r) {
        const bool atEnd = e.points[r] == a || e.points[r] == b;
        const bool term = w0.curvature[r] != 0.0;
        if (!atEnd && !term) continue;  // complex real-part slot of continuous-critical: not covered
        EXPECT_EQ(term, !atEnd) << "interior critical rows carry the term, end rows do not";
        // A switch of the point inside the stencil, or a nearly degenerate critical point
        // (FD of a near-singular tau*(x)), is no test of the formula: skip and count.
        bool jumped = false;
        for (int k = 0; k < m && !jumped; ++k)
          for (double sgn : {-1.0, 1.0}) {
            VectorXd xs = x;
            xs[k] += sgn * step;
            run(*f, w, map, xs, a, b);
            if (std::abs(w.points[r] - e.points[r]) > 1e-3 * (b - a) || (w.curvature[r] != 0.0) != term) jumped = true;
          }
        if (jumped || (term && std::abs(w0.curvature[r]) * h * h < 1e-2 * scale)) {
          ++skipped;
          continue;
        }
        MatrixXd Hw = MatrixXd::Zero(m, m);
        for (int j = 0; j <= K; ++j) Hw += w0.value(r, j) * (map.C[j] + map.C[j].transpose());
        MatrixXd Hfull = Hw;
        VectorXd scratch(m);
        cc::addCriticalPointHessianTerm(w0, r, dc, 1.0, Hfull, scratch);
        const MatrixXd fd = contacto::testing::centralJacobian(
            [&](const VectorXd& xx) -> VectorXd { return run(*f, w, map, xx, a, b).jac.row(r).transpose(); }, x, step);
        const double tol = 1e-5 * (1.0 + fd.cwiseAbs().maxCoeff());
        EXPECT_LE((Hfull - fd).cwiseAbs().maxCoeff(), tol)
            << contacto::toString(f->kind()) << " K=" << K << " trial " << trial << " row " << r << " tau " << e.points[r]
            << "\nW + term\n" << Hfull << "\nfd\n" << fd;
        if (term) {
          ++interior;
          missedWithoutTerm += (Hw - fd).cwiseAbs().maxCoeff() > 100.0 * tol;
          // A multiplier scales the term linearly.
          MatrixXd H2 = MatrixXd::Zero(m, m), H3 = MatrixXd::Zero(m, m);
          cc::addCriticalPointHessianTerm(w0, r, dc, 1.0, H2, scratch);
          cc::addCriticalPointHessianTerm(w0, r, dc, -2.5, H3, scratch);
          EXPECT_LE((H3 + 2.5 * H2).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + H2.cwiseAbs().maxCoeff()));
        } else {
          ++ends;
        }
      }
    }
  }
  EXPECT_GT(interior, 200);
  EXPECT_GT(ends, 50);
  EXPECT_GE(missedWithoutTerm, interior * 9 / 10) << "W alone should miss the Hessian at interior points";
  EXPECT_LE(skipped, (interior + ends) / 5);
  RecordProperty("interior", interior);
  RecordProperty("ends", ends);
  RecordProperty("skipped", skipped);
}

// A workspace belongs to the formulation that made it: a wrong-sized one is rejected (instead of
// writing out of bounds), and an equally sized one made by another formulation does not serve
// that formulation's cached weights.
TEST(Formulations, WeightsWorkspaceIsCheckedAndItsCacheIsPerFormulation) {
  const int K = 5;
  cc::ContinuousMin fmin(K);
  cc::Sampled fs(K, 6);  // 6 rows, like the hull
  cc::Hull fh(K);
  std::vector<double> c{0.3, -1.0, 2.0, 0.5, -4.0, 1.5}, values(6), jac(6 * 2);
  const MatrixXd dc = MatrixXd::Ones(K + 1, 2);
  auto wmin = fmin.makeWeights();
  try {
    fs.evaluate(-0.1, 0.1, c, dc, values, jac, wmin);
    FAIL() << "a continuous-min workspace was accepted by the sampled formulation";
  } catch (const contacto::NumericError& e) {
    EXPECT_NE(std::string(e.what()).find("weights workspace is 1 x 6, expected 6 x 6"), std::string::npos) << e.what();
  }
  auto shared = fs.makeWeights();
  fs.evaluateValues(-0.1, 0.1, c, values, shared);
  fh.evaluateValues(-0.1, 0.1, c, values, shared);
  std::vector<double> beta(K + 1);
  contacto::poly::bernsteinCoefficients(c, -0.1, 0.1, beta);
  for (int k = 0; k <= K; ++k) EXPECT_NEAR(values[k], beta[k], 1e-13) << k;
  // Bad sizes in the Hessian helper.
  auto w = fmin.makeWeights();
  fmin.evaluate(-0.1, 0.1, c, dc, std::span<double>(values.data(), 1), jac, w);
  MatrixXd Hm = MatrixXd::Zero(2, 2);
  VectorXd scratch(2), tiny(1);
  EXPECT_NO_THROW(cc::addCriticalPointHessianTerm(w, 0, dc, 1.0, Hm, scratch));
  EXPECT_THROW(cc::addCriticalPointHessianTerm(w, 1, dc, 1.0, Hm, scratch), contacto::NumericError);
  EXPECT_THROW(cc::addCriticalPointHessianTerm(w, 0, dc, 1.0, Hm, tiny), contacto::NumericError);
  MatrixXd H3 = MatrixXd::Zero(3, 3);
  EXPECT_THROW(cc::addCriticalPointHessianTerm(w, 0, dc, 1.0, H3, scratch), contacto::NumericError);
}

// Hot path: evaluate() (IPOPT callbacks) and the Hessian helper allocate nothing once the
// workspace exists, for every formulation, on changing intervals and coefficients.
TEST(Formulations, EvaluationAllocatesNothing) {
  std::mt19937 rng(26);
  std::normal_distribution<double> N(0.0, 1.0);
  const int K = 5, m = 20;
  std::vector<std::vector<double>> coefs(50, std::vector<double>(K + 1));
  for (auto& c : coefs)
    for (int j = 0; j <= K; ++j) c[j] = N(rng) * std::pow(3.0, j);
  const MatrixXd dc = MatrixXd::Random(K + 1, m);
  MatrixXd H = MatrixXd::Zero(m, m);
  VectorXd scratch(m);
  for (const auto& f : allFormulations(K)) {
    auto w = f->makeWeights();
    const int nc = f->constraintsPerInterval();
    std::vector<double> values(nc), jac(nc * m);
    const std::size_t before = contacto::testing::allocationCount();
    for (std::size_t i = 0; i < coefs.size(); ++i) {
      const double h = 0.1 + 0.01 * static_cast<double>(i % 3);
      f->evaluate(-h, h, coefs[i], dc, values, jac, w);
      f->evaluateValues(-h, h, coefs[i], values, w);
      for (int r = 0; r < nc; ++r) cc::addCriticalPointHessianTerm(w, r, dc, 0.5, H, scratch);
    }
    EXPECT_EQ(contacto::testing::allocationCount(), before) << contacto::toString(f->kind());
  }
}
