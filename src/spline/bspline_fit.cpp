// Least-squares B-spline fit with an optional derivative-energy smoothing term.
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "contacto/core/error.hpp"
#include "contacto/spline/bspline.hpp"
#include "contacto/spline/gauss_legendre.hpp"

namespace contacto {

namespace {

/// Up to this many control points the fit also checks the rank on the eigenvalues of the normal
/// matrix (O(n^3)); above it the banded Cholesky's pivots alone decide.
constexpr int kDenseRankCheckLimit = 200;

}  // namespace

BSpline BSpline::fit(int degree, std::vector<double> knots, const std::vector<double>& times,
                     const Eigen::MatrixXd& samples, double smoothing, int smoothing_derivative) {
  const std::string where = "BSpline::fit: ";
  const Eigen::Index d = samples.rows();
  if (d < 1) throw InputError(where + "samples: 0 rows, expected dimension >= 1");
  const long n_guess = static_cast<long>(knots.size()) - degree - 1;
  // The constructor validates degree and knots (control points are solved for below).
  BSpline spline(degree, std::move(knots), Eigen::MatrixXd::Zero(d, std::max<long>(n_guess, 0)));
  const int p = spline.degree();
  const int n = spline.numControlPoints();
  const std::size_t m = times.size();
  if (static_cast<std::size_t>(samples.cols()) != m)
    throw InputError(where + "samples has " + std::to_string(samples.cols()) + " columns, expected one per time (" +
                     std::to_string(m) + ")");
  for (std::size_t i = 0; i < m; ++i) {
    if (!std::isfinite(times[i]) || times[i] < spline.t0() || times[i] > spline.t1())
      throw InputError(where + "times[" + std::to_string(i) + "] = " + std::to_string(times[i]) +
                       ": expected a finite time in [t0, t1] = [" + std::to_string(spline.t0()) + ", " +
                       std::to_string(spline.t1()) + "]");
    for (Eigen::Index r = 0; r < d; ++r)
      if (!std::isfinite(samples(r, i)))
        throw InputError(where + "samples(" + std::to_string(r) + ", " + std::to_string(i) + "): expected a finite number");
  }
  if (!std::isfinite(smoothing) || smoothing < 0)
    throw InputError(where + "smoothing = " + std::to_string(smoothing) + ": expected a finite number >= 0");
  const int s = smoothing_derivative == -1 ? (p >= 3 ? 3 : 2) : smoothing_derivative;
  if (smoothing > 0 && (s < 1 || s > p))
    throw InputError(where + "smoothing_derivative = " + std::to_string(s) + ": expected 1..degree = " +
                     std::to_string(p) + " (a positive smoothing penalizes the energy of that derivative)");
  if (smoothing == 0 && m < static_cast<std::size_t>(n))
    throw InputError(where + std::to_string(m) + " samples for " + std::to_string(n) +
                     " control points: expected at least as many samples as control points");

  // Normal equations (B^T B + smoothing G) X = B^T Y, X = P^T (n x d); B_ik = N_k(t_i),
  // G_kl = integral N_k^{(s)} N_l^{(s)} dt. Both are banded with bandwidth p: stored as a band
  // (band(i, i - j) = A_ij for 0 <= i - j <= p), so a fit costs O(m p^2 + n p^2 d), not O(n^3):
  // the CSV loader refits with thousands of control points (motion_fit.hpp).
  Eigen::MatrixXd band = Eigen::MatrixXd::Zero(n, p + 1);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, d);
  Eigen::VectorXd N(p + 1);
  auto accumulate = [&](int first, const Eigen::VectorXd& values, double weight) {
    for (int a = 0; a <= p; ++a)
      for (int b = 0; b <= a; ++b) band(first + a, a - b) += weight * values[a] * values[b];
  };
  int first = 0;
  for (std::size_t i = 0; i < m; ++i) {
    spline.basisFunctions(times[i], 0, first, N);
    accumulate(first, N, 1.0);
    rhs.middleRows(first, p + 1).noalias() += N * samples.col(i).transpose();
  }
  if (smoothing > 0) {
    // N^{(s)} has degree p - s on a span: p + 1 Gauss points integrate its square exactly.
    Eigen::VectorXd x, w;
    gaussLegendre(p + 1, x, w);
    const std::vector<double>& U = spline.knots();
    for (int span = p; span < n; ++span) {
      const double a = U[span], b = U[span + 1];
      if (!(a < b)) continue;
      const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
      for (int g = 0; g <= p; ++g) {
        spline.basisOnSpan(span, mid + half * x[g], s, N.data());
        accumulate(span - p, N, smoothing * w[g] * half);
      }
    }
  }
  auto illPosed = [&](double rcond) {
    return InputError(where + "ill-posed least-squares problem (reciprocal condition number " + std::to_string(rcond) +
                      "): the " + std::to_string(m) + " sample times do not determine the " + std::to_string(n) +
                      " control points (every span's control points need samples nearby: Schoenberg–Whitney)");
  };
  if (n <= kDenseRankCheckLimit) {
    // Rank check on the eigenvalues (A is symmetric positive semi-definite). LDLT's rcond()
    // cannot be used: its solve pseudo-inverts zero pivots and the estimate misses rank loss.
    // O(n^3), affordable for the small fits of generated motions.
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k <= std::min(i, p); ++k) A(i, i - k) = A(i - k, i) = band(i, k);
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues();
    const double rcond = eig.maxCoeff() > 0 ? eig.minCoeff() / eig.maxCoeff() : 0.0;
    const Eigen::LLT<Eigen::MatrixXd> llt(A);
    if (llt.info() != Eigen::Success || !(rcond > 1e-13)) throw illPosed(rcond);
    // The dense solve keeps the small fits (every generated motion) bit-identical to before.
    const Eigen::MatrixXd X = llt.solve(rhs);
    spline.setControlPoints(X.transpose());
    return spline;
  }
  // Larger fits: banded Cholesky A = L L^T in place (L stored in the same band layout). A pivot
  // that loses all but 1e-13 of its diagonal means a basis function the samples cannot tell from
  // its neighbours (the large-n counterpart of the eigenvalue check above).
  for (int j = 0; j < n; ++j) {
    double pivot = band(j, 0);
    for (int k = std::max(0, j - p); k < j; ++k) pivot -= band(j, j - k) * band(j, j - k);
    if (!(pivot > 1e-13 * band(j, 0)) || !(band(j, 0) > 0)) throw illPosed(band(j, 0) > 0 ? pivot / band(j, 0) : 0.0);
    band(j, 0) = std::sqrt(pivot);
    for (int i = j + 1; i <= std::min(n - 1, j + p); ++i) {
      double v = band(i, i - j);
      for (int k = std::max(0, i - p); k < j; ++k) v -= band(i, i - k) * band(j, j - k);
      band(i, i - j) = v / band(j, 0);
    }
  }
  // Forward (L Z = rhs) and backward (L^T X = Z) substitution.
  Eigen::MatrixXd X = rhs;
  for (int i = 0; i < n; ++i) {
    for (int k = std::max(0, i - p); k < i; ++k) X.row(i) -= band(i, i - k) * X.row(k);
    X.row(i) /= band(i, 0);
  }
  for (int i = n - 1; i >= 0; --i) {
    for (int k = i + 1; k <= std::min(n - 1, i + p); ++k) X.row(i) -= band(k, k - i) * X.row(k);
    X.row(i) /= band(i, 0);
  }
  spline.setControlPoints(X.transpose());
  return spline;
}

}  // namespace contacto
