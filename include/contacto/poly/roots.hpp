#pragma once
// Roots of a real polynomial. Degrees 1..4 in closed form (linear; quadratic with the
// cancellation-free formula; cubic by Cardano or the trigonometric form, then deflation;
// quartic by Ferrari with the resolvent cubic); degrees 5..kMaxDegree by the eigenvalues of the
// companion matrix (fixed-capacity Eigen matrices: no heap). Real roots are polished by Newton
// on the original polynomial (a step is kept only if it lowers |p|).
//
// Robustness rules (documented because callers depend on them):
// - Effective degree: a leading coefficient with |c_n| <= kNegligibleLeading * max_{i<n} |c_i|
//   is dropped (repeatedly). The dropped roots lie beyond ~1/kNegligibleLeading in magnitude
//   (relative to the coefficient scale); criticalPoints() applies the rule after mapping the
//   interval to [-1, 1], where it means "the term is invisible on the interval".
// - Exact zero roots (c_0 = ... = c_{k-1} = 0) are factored out and reported once.
// - A complex pair whose real part x is a root to rounding level
//   (|p(x)| <= 32 eps sum |c_i| |x|^i) is reported as a real (double) root.
// - A multiple root may be reported once or up to its multiplicity times as nearby values; its
//   accuracy is the inherent eps^(1/multiplicity).
// - The zero polynomial (all coefficients 0) and constants have no roots (count 0).
#include <span>

namespace contacto::poly {

/// See the file comment: relative threshold below which a leading coefficient is dropped.
inline constexpr double kNegligibleLeading = 1e-13;

/// A root: real (im == 0) or one entry per complex-conjugate pair (im > 0 is the magnitude of the
/// imaginary part; the pair is re +- i im).
struct Root {
  double re;
  double im;
};

/// Degree after dropping negligible leading coefficients (0 for constants and the zero polynomial).
int effectiveDegree(std::span<const double> c);

/// All roots of sum c[i] t^i, real ones and one entry per conjugate pair, sorted by re.
/// out.size() must be >= c.size() - 1. Returns the number written. Checks its input (NumericError).
int roots(std::span<const double> c, std::span<Root> out);

/// Real roots of sum c[i] t^i, ascending. out.size() must be >= c.size() - 1. Returns the count.
int realRoots(std::span<const double> c, std::span<double> out);

namespace detail {
/// Unchecked core used by the hot paths: c has n + 1 entries (n <= kMaxDegree); polish selects
/// Newton polishing of the real roots on c. Returns the count, sorted by re.
int solveRoots(const double* c, int n, Root* out, bool polish);
/// Newton polishing of an approximate real root x of c (degree n); keeps steps that lower |p|.
double polishRoot(const double* c, int n, double x);
/// Real roots of c (degree n) in [lo, hi], ascending, by recursive isolation (roots of p' bound
/// monotone segments; safeguarded Newton on each sign change). Robust to tiny leading
/// coefficients; a root of even multiplicity without sign change may be missed (harmless for
/// extrema: p' not changing sign is no extremum). out needs n entries.
int realRootsIn(const double* c, int n, double lo, double hi, double* out);
}  // namespace detail

}  // namespace contacto::poly
