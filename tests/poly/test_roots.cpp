// Roots of polynomials built from known roots (the expansion is done here, independently).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/poly/roots.hpp"

namespace cp = contacto::poly;

namespace {

// lead * prod (t - r_i) * (extra quadratic factors t^2 + p t + q without real roots).
std::vector<double> fromRoots(const std::vector<double>& rs, double lead = 1.0,
                              const std::vector<std::pair<double, double>>& complexFactors = {}) {
  std::vector<double> c{lead};
  auto mul = [&](const std::vector<double>& f) {
    std::vector<double> r(c.size() + f.size() - 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t j = 0; j < f.size(); ++j) r[i + j] += c[i] * f[j];
    c = r;
  };
  for (double r : rs) mul({-r, 1.0});
  for (auto [p, q] : complexFactors) mul({q, p, 1.0});
  return c;
}

std::vector<double> solve(const std::vector<double>& c) {
  std::vector<double> out(c.size());
  const int k = cp::realRoots(c, out);
  out.resize(k);
  return out;
}

// Every expected root is found within tol, and every found root is within tol of an expected one.
void expectRoots(const std::vector<double>& c, const std::vector<double>& expected, double tol,
                 const std::string& label) {
  const auto found = solve(c);
  for (double e : expected) {
    double best = std::numeric_limits<double>::infinity();
    for (double f : found) best = std::min(best, std::abs(f - e));
    EXPECT_LE(best, tol * std::max(1.0, std::abs(e))) << label << ": root " << e << " not found";
  }
  for (double f : found) {
    double best = std::numeric_limits<double>::infinity();
    for (double e : expected) best = std::min(best, std::abs(f - e));
    EXPECT_LE(best, tol * std::max(1.0, std::abs(f))) << label << ": spurious root " << f;
  }
  EXPECT_TRUE(std::is_sorted(found.begin(), found.end())) << label;
}

}  // namespace

TEST(Roots, ClosedFormsOnSimpleRoots) {
  expectRoots(fromRoots({0.7}, 3.0), {0.7}, 1e-14, "linear");
  expectRoots(fromRoots({-1.0, 2.5}), {-1.0, 2.5}, 1e-14, "quadratic");
  expectRoots(fromRoots({1e-9, 1e6}), {1e-9, 1e6}, 1e-12, "quadratic, disparate roots (cancellation)");
  expectRoots(fromRoots({-2.0, 0.5, 3.0}, -2.0), {-2.0, 0.5, 3.0}, 1e-13, "cubic, three real");
  expectRoots(fromRoots({0.3}, 1.0, {{0.4, 2.0}}), {0.3}, 1e-13, "cubic, one real");
  expectRoots(fromRoots({-1.5, -0.2, 0.9, 2.0}, 0.5), {-1.5, -0.2, 0.9, 2.0}, 1e-12, "quartic, four real");
  expectRoots(fromRoots({-0.4, 1.1}, 1.0, {{1.0, 3.0}}), {-0.4, 1.1}, 1e-12, "quartic, two real");
  expectRoots(fromRoots({}, 1.0, {{1.0, 3.0}, {-0.5, 1.0}}), {}, 1e-12, "quartic, none real");
  expectRoots(fromRoots({-1.0, 1.0}, 1.0, {{0.0, 4.0}}), {-1.0, 1.0}, 1e-12, "biquadratic");
  expectRoots(fromRoots({-2, -1, 0.5, 1, 3}), {-2, -1, 0.5, 1, 3}, 1e-11, "quintic (companion)");
  expectRoots(fromRoots({-2, -1, 0.5, 1, 3, 4.5}), {-2, -1, 0.5, 1, 3, 4.5}, 1e-10, "sextic (companion)");
  expectRoots(fromRoots({0.0, 0.0, 2.0}), {0.0, 2.0}, 1e-14, "exact zero roots");
}

TEST(Roots, MultipleRootsAreFoundToTheirInherentAccuracy) {
  // Accuracy of an m-fold root is ~ eps^(1/m): double ~1e-8, triple ~1e-5.
  expectRoots(fromRoots({1.5, 1.5}), {1.5}, 1e-7, "double, quadratic");
  expectRoots(fromRoots({0.3, 0.3, -1.0}), {0.3, -1.0}, 1e-7, "double, cubic");
  expectRoots(fromRoots({0.7, 0.7, 0.7}), {0.7}, 1e-4, "triple, cubic");
  expectRoots(fromRoots({-0.5, -0.5, 2.0, 2.0}), {-0.5, 2.0}, 1e-7, "two doubles, quartic");
  expectRoots(fromRoots({0.25, 0.25, 0.25, -1.0}), {0.25, -1.0}, 1e-4, "triple, quartic");
  expectRoots(fromRoots({1.0, 1.0}, 1.0, {{0.0, 1.0}}), {1.0}, 1e-7, "double + complex pair, quartic");
  expectRoots(fromRoots({-1.0, 0.5, 0.5, 0.5, 2.0}), {-1.0, 0.5, 2.0}, 1e-4, "triple, quintic");
}

TEST(Roots, ClusteredRoots) {
  expectRoots(fromRoots({1.0, 1.0 + 1e-4}), {1.0, 1.0 + 1e-4}, 1e-10, "quadratic cluster");
  expectRoots(fromRoots({1.0, 1.001, 1.002}), {1.0, 1.001, 1.002}, 1e-8, "cubic cluster");
  expectRoots(fromRoots({-0.2, 0.5, 0.501, 0.502}), {-0.2, 0.5, 0.501, 0.502}, 1e-7, "quartic cluster");
}

TEST(Roots, NearZeroLeadingCoefficientFallsBackOrKeepsTheFarRoot) {
  // 1e-17 t^3 + (t - 1)(t - 2): the cubic term is negligible -> degree 2.
  auto c = fromRoots({1.0, 2.0});
  c.push_back(1e-17);
  EXPECT_EQ(cp::effectiveDegree(c), 2);
  expectRoots(c, {1.0, 2.0}, 1e-12, "negligible cubic term");
  // 1e-8 t^3 + (t - 1)(t - 2): genuinely cubic; the third root is near -1e8 (first order).
  c.back() = 1e-8;
  EXPECT_EQ(cp::effectiveDegree(c), 3);
  // Reference: Newton in long double from the unperturbed roots (first-order shifts are
  // +1e-8 and -8e-8, far above the tolerance, so the reference must be computed).
  auto reference = [&](long double x) {
    for (int it = 0; it < 50; ++it) {
      long double f = 0, df = 0;
      for (int i = static_cast<int>(c.size()) - 1; i >= 0; --i) {
        df = df * x + f;
        f = f * x + c[i];
      }
      x -= f / df;
    }
    return static_cast<double>(x);
  };
  const auto found = solve(c);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_NEAR(found[1], reference(1.0L), 1e-14);
  EXPECT_NEAR(found[2], reference(2.0L), 1e-14);
  EXPECT_NEAR(found[0] / reference(-1e8L), 1.0, 1e-12);
  // Quartic with a tiny leading term.
  auto q = fromRoots({-0.5, 0.25, 1.5});
  q.push_back(1e-16);
  expectRoots(q, {-0.5, 0.25, 1.5}, 1e-12, "negligible quartic term");
  // Zero polynomial and constants: no roots.
  EXPECT_TRUE(solve({0.0, 0.0, 0.0}).empty());
  EXPECT_TRUE(solve({2.0}).empty());
}

TEST(Roots, RandomPolynomialsFromKnownRoots) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2.0, 2.0), L(0.2, 5.0);
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 1 + trial % 8;
    std::vector<double> rs;
    while (static_cast<int>(rs.size()) < n) {
      const double r = U(rng);
      bool far = true;
      for (double s : rs) far = far && std::abs(r - s) > 0.05;
      if (far) rs.push_back(r);
    }
    std::sort(rs.begin(), rs.end());
    const auto c = fromRoots(rs, (trial % 2 ? -1.0 : 1.0) * L(rng));
    const auto found = solve(c);
    ASSERT_EQ(found.size(), rs.size()) << "trial " << trial;
    for (std::size_t i = 0; i < rs.size(); ++i) EXPECT_NEAR(found[i], rs[i], 1e-9) << "trial " << trial;
  }
}

TEST(Roots, ComplexPairsAreReportedOnceWithTheirRealPart) {
  const auto c = fromRoots({0.5}, 2.0, {{-2.0 * 0.3, 0.3 * 0.3 + 0.8 * 0.8}});  // 0.3 +- 0.8i
  std::vector<cp::Root> out(c.size());
  const int k = cp::roots(c, out);
  ASSERT_EQ(k, 2);
  EXPECT_NEAR(out[0].re, 0.3, 1e-13);
  EXPECT_NEAR(out[0].im, 0.8, 1e-13);
  EXPECT_NEAR(out[1].re, 0.5, 1e-14);
  EXPECT_EQ(out[1].im, 0.0);
}

TEST(Roots, BadInputThrowsWithMessage) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> out(4);
  try {
    cp::realRoots(std::vector<double>{1.0, nan, 2.0}, out);
    FAIL();
  } catch (const contacto::NumericError& e) {
    EXPECT_NE(std::string(e.what()).find("coefficient 1 is nan"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cp::realRoots(std::vector<double>{1.0, std::numeric_limits<double>::infinity()}, out),
               contacto::NumericError);
  EXPECT_THROW(cp::realRoots(std::vector<double>{}, out), contacto::NumericError);
  std::vector<double> small(1);
  EXPECT_THROW(cp::realRoots(std::vector<double>{1.0, 2.0, 3.0}, small), contacto::NumericError);
}

TEST(Roots, FarRootFromASmallLeadingCoefficientKeepsTheNearRootsAccurate) {
  // 1e-6 t^4 + (t - 0.1)(t - 0.2)(t + 0.3): Taylor-like, the quartic term puts a root near -1e6.
  auto c = fromRoots({0.1, 0.2, -0.3});
  c.push_back(1e-6);
  std::vector<double> out(4);
  const int k = cp::realRoots(c, out);
  ASSERT_GE(k, 3);
  // The three near roots move by O(1e-6 * r^4 / p'(r)); check the residual instead of positions.
  int near = 0;
  for (int i = 0; i < k; ++i) {
    if (std::abs(out[i]) > 1.0) continue;
    ++near;
    double f = 0.0, scale = 0.0;
    for (int j = static_cast<int>(c.size()) - 1; j >= 0; --j) {
      f = f * out[i] + c[j];
      scale = scale * std::abs(out[i]) + std::abs(c[j]);
    }
    EXPECT_LE(std::abs(f), 1e-14 * scale) << "root " << out[i];
  }
  EXPECT_EQ(near, 3);
}
