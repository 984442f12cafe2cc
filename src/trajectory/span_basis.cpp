#include <algorithm>

#include "contacto/trajectory/interval_derivatives.hpp"

namespace contacto {

SpanBasis spanBasis(const BSpline& q, double s_a, double s_b, int rows) {
  if (rows < 1) throw InputError("spanBasis: rows = " + std::to_string(rows) + ", expected >= 1");
  SpanBasis b;
  b.span = q.spanOfInterval(s_a, s_b);
  b.first = q.firstControlPoint(b.span);
  b.degree = q.degree();
  b.s_mid = 0.5 * (s_a + s_b);
  b.half_width = 0.5 * (s_b - s_a);
  const Eigen::MatrixXd M = q.spanPolynomialMatrix(b.span, b.s_mid);
  b.coefficients = Eigen::MatrixXd::Zero(rows, b.degree + 1);
  const int copy = std::min(rows, b.degree + 1);
  b.coefficients.topRows(copy) = M.topRows(copy);
  return b;
}

}  // namespace contacto
