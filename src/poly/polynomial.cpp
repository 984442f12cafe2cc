#include "contacto/poly/polynomial.hpp"

#include <cmath>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/poly/checks.hpp"

namespace contacto::poly {

std::size_t derivative(std::span<const double> c, std::span<double> out) {
  if (c.size() <= 1) return 0;
  const std::size_t n = c.size() - 1;
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(i + 1) * c[i + 1];
  return n;
}

void shift(std::span<const double> c, double s, std::span<double> out) {
  const std::size_t size = c.size();
  if (out.data() != c.data())
    for (std::size_t i = 0; i < size; ++i) out[i] = c[i];
  if (size <= 1 || s == 0.0) return;
  const std::size_t n = size - 1;
  // Repeated synthetic division by (t - (-s)): after pass k, out[k] is the k-th Taylor coefficient.
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = n; j-- > k;) out[j] += s * out[j + 1];
}

void scale(std::span<const double> c, double s, std::span<double> out) {
  double power = 1.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    out[i] = c[i] * power;
    power *= s;
  }
}

void rescaleToUnit(std::span<const double> c, double a, double b, std::span<double> out) {
  shift(c, a, out);
  scale(out.first(c.size()), b - a, out);
}

void rescaleToSymmetric(std::span<const double> c, double a, double b, std::span<double> out) {
  shift(c, 0.5 * (a + b), out);
  scale(out.first(c.size()), 0.5 * (b - a), out);
}

void requireCoefficients(std::span<const double> c, const char* where) {
  if (c.empty()) throw NumericError(std::string(where) + ": no coefficients (expected at least one)");
  if (c.size() - 1 > static_cast<std::size_t>(kMaxDegree))
    throw NumericError(std::string(where) + ": degree " + std::to_string(c.size() - 1) +
                       " exceeds the supported maximum " + std::to_string(kMaxDegree));
  for (std::size_t i = 0; i < c.size(); ++i)
    if (!std::isfinite(c[i]))
      throw NumericError(std::string(where) + ": coefficient " + std::to_string(i) + " is " +
                         std::to_string(c[i]) + " (expected a finite number)");
}

void requireInterval(double a, double b, const char* where) {
  if (!std::isfinite(a) || !std::isfinite(b))
    throw NumericError(std::string(where) + ": interval [a, b] = [" + std::to_string(a) + ", " +
                       std::to_string(b) + "] has a non-finite end (expected finite a < b)");
  if (!(a < b))
    throw NumericError(std::string(where) + ": empty or reversed interval [a, b] = [" + std::to_string(a) +
                       ", " + std::to_string(b) + "] (expected a < b)");
}

}  // namespace contacto::poly
