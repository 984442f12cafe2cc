#include "contacto/certify/polynomial_bounds.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "contacto/core/error.hpp"

namespace contacto::certify {

namespace {

constexpr int kMaxDegree = 15;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// binom(i, j) / binom(n, j) enclosed (Bernstein conversion weights), for n <= kMaxDegree.
struct BernsteinWeights {
  std::array<std::array<std::array<Interval, kMaxDegree + 1>, kMaxDegree + 1>, kMaxDegree + 1> w;
  BernsteinWeights() {
    for (int n = 0; n <= kMaxDegree; ++n)
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= i; ++j) {
          // binom(i, j) / binom(n, j) = prod_{m=0..j-1} (i - m) / (n - m): exact integers, interval quotient
          Interval r(1.0);
          for (int m = 0; m < j; ++m) r = r * static_cast<double>(i - m) / static_cast<double>(n - m);
          w[static_cast<std::size_t>(n)][static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = r;
        }
  }
};

const BernsteinWeights& weights() {
  static const BernsteinWeights table;
  return table;
}

struct Node {
  double a = 0.0, b = 0.0;
  double lower = 0.0, upper = 0.0;
  Interval value_a, value_b;  // P(a), P(b) enclosures
};

/// Bernstein bounds of P on [a, b]: coefficients of P(a + w u), w = b - a, u in [0, 1].
Node bernstein(std::span<const Interval> c, double a, double b) {
  const int n = static_cast<int>(c.size()) - 1;
  std::array<Interval, kMaxDegree + 1> d{};
  for (int j = 0; j <= n; ++j) d[static_cast<std::size_t>(j)] = c[static_cast<std::size_t>(j)];
  // Taylor shift by a (repeated synthetic division): d_j = sum_{m >= j} binom(m, j) c_m a^(m - j).
  if (a != 0.0)
    for (int k = 0; k < n; ++k)
      for (int j = n - 1; j >= k; --j) d[static_cast<std::size_t>(j)] += d[static_cast<std::size_t>(j + 1)] * a;
  // Scale by w^j.
  const Interval w = Interval(b) - a;
  Interval wj = w;
  for (int j = 1; j <= n; ++j) {
    d[static_cast<std::size_t>(j)] = d[static_cast<std::size_t>(j)] * wj;
    wj = wj * w;
  }
  const auto& W = weights().w[static_cast<std::size_t>(n)];
  Node node;
  node.a = a;
  node.b = b;
  node.lower = kInf;
  node.upper = -kInf;
  Interval last;
  for (int i = 0; i <= n; ++i) {
    Interval bi = d[0];
    for (int j = 1; j <= i; ++j) bi += W[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] * d[static_cast<std::size_t>(j)];
    node.lower = std::min(node.lower, bi.lower());
    node.upper = std::max(node.upper, bi.upper());
    if (i == 0) node.value_a = bi;
    last = bi;
  }
  node.value_b = last;  // b_n = P(b)
  return node;
}

}  // namespace

PolynomialBounds polynomialBounds(std::span<const Interval> coefficients, double tau_lo, double tau_hi,
                                  const PolynomialBoundSettings& settings) {
  const int n = static_cast<int>(coefficients.size()) - 1;
  if (n < 0 || n > kMaxDegree) throw NumericError("polynomialBounds: degree must be in 0..15");
  if (!(tau_lo <= tau_hi)) throw NumericError("polynomialBounds: expected tau_lo <= tau_hi");
  PolynomialBounds out;
  out.lower = -kInf;
  out.upper = kInf;
  for (const Interval& c : coefficients)
    if (!isfinite(c)) return out;
  out.finite = true;

  // Leaves cover [tau_lo, tau_hi]; the lowest-bound leaf is refined first. Few leaves: a vector.
  std::array<Node, 128> leaves;
  const int capacity = std::min<int>(static_cast<int>(leaves.size()) - 1, std::max(1, settings.max_nodes));
  int count = 0;
  leaves[static_cast<std::size_t>(count++)] = bernstein(coefficients, tau_lo, tau_hi);
  out.nodes = 1;
  const Node& root = leaves[0];
  out.estimate = std::min(root.value_a.upper(), root.value_b.upper());
  out.argmin = root.value_a.upper() <= root.value_b.upper() ? tau_lo : tau_hi;
  while (true) {
    int worst = 0;
    for (int i = 1; i < count; ++i)
      if (leaves[static_cast<std::size_t>(i)].lower < leaves[static_cast<std::size_t>(worst)].lower) worst = i;
    const Node node = leaves[static_cast<std::size_t>(worst)];
    const double tol = std::max(settings.absolute_tolerance, settings.relative_tolerance * std::fabs(out.estimate));
    if (node.lower >= out.estimate - tol || out.nodes + 2 > capacity) break;
    const double m = 0.5 * node.a + 0.5 * node.b;
    if (!(m > node.a && m < node.b)) break;  // no double strictly inside: cannot split further
    const Node left = bernstein(coefficients, node.a, m);
    const Node right = bernstein(coefficients, m, node.b);
    out.nodes += 2;
    leaves[static_cast<std::size_t>(worst)] = left;
    leaves[static_cast<std::size_t>(count++)] = right;
    if (left.value_b.upper() < out.estimate) {
      out.estimate = left.value_b.upper();
      out.argmin = m;
    }
  }
  out.lower = kInf;
  out.upper = -kInf;
  for (int i = 0; i < count; ++i) {
    out.lower = std::min(out.lower, leaves[static_cast<std::size_t>(i)].lower);
    out.upper = std::max(out.upper, leaves[static_cast<std::size_t>(i)].upper);
  }
  return out;
}

}  // namespace contacto::certify
