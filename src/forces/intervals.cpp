#include "contacto/forces/intervals.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "contacto/core/error.hpp"

namespace contacto {

std::vector<double> mergeBreakpoints(const std::vector<std::vector<double>>& lists) {
  if (lists.empty()) throw InputError("mergeBreakpoints: no breakpoint list given");
  for (std::size_t l = 0; l < lists.size(); ++l) {
    const auto& b = lists[l];
    if (b.size() < 2) throw InputError("mergeBreakpoints: list " + std::to_string(l) + " has fewer than 2 breakpoints");
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (!std::isfinite(b[i]))
        throw InputError("mergeBreakpoints: list " + std::to_string(l) + " has a non-finite breakpoint");
      if (i > 0 && !(b[i] > b[i - 1]))
        throw InputError("mergeBreakpoints: list " + std::to_string(l) + " is not strictly increasing at index " +
                         std::to_string(i));
    }
  }
  const double t0 = lists.front().front(), t1 = lists.front().back();
  const double tol = 1e-13 * (t1 - t0);
  for (std::size_t l = 1; l < lists.size(); ++l)
    if (std::abs(lists[l].front() - t0) > tol || std::abs(lists[l].back() - t1) > tol)
      throw InputError("mergeBreakpoints: list " + std::to_string(l) + " spans [" + std::to_string(lists[l].front()) +
                       ", " + std::to_string(lists[l].back()) + "], expected the same end points [" +
                       std::to_string(t0) + ", " + std::to_string(t1) + "]");
  std::vector<double> all;
  for (const auto& b : lists) all.insert(all.end(), b.begin(), b.end());
  std::sort(all.begin(), all.end());
  std::vector<double> merged;
  for (const double v : all)
    if (merged.empty() || v - merged.back() > tol) merged.push_back(v);
  merged.front() = t0;  // exact end points
  merged.back() = t1;
  return merged;
}

std::vector<std::pair<double, double>> subdivideIntervals(const std::vector<double>& breakpoints, double max_length) {
  if (!(max_length > 0.0) || !std::isfinite(max_length))
    throw InputError("settings.max_interval_length = " + std::to_string(max_length) + ": expected a finite value > 0");
  if (breakpoints.size() < 2) throw InputError("subdivideIntervals: expected at least 2 breakpoints");
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i + 1 < breakpoints.size(); ++i) {
    const double a = breakpoints[i], b = breakpoints[i + 1];
    if (!(b > a)) throw InputError("subdivideIntervals: breakpoints not strictly increasing at index " + std::to_string(i));
    // A relative slack so that a piece of exactly max_length is not split in two by rounding.
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a) / max_length * (1.0 - 1e-12))));
    for (int k = 0; k < pieces; ++k) {
      const double ta = k == 0 ? a : a + (b - a) * k / pieces;
      const double tb = k + 1 == pieces ? b : a + (b - a) * (k + 1) / pieces;
      out.emplace_back(ta, tb);
    }
  }
  return out;
}

std::vector<std::pair<double, double>> fixedIntervals(const std::vector<double>& b, const std::vector<double>& knots) {
  const std::string field = "settings.interval_boundaries";
  if (knots.size() < 2) throw InputError("fixedIntervals: expected at least 2 knots");
  if (b.size() < 2) throw InputError(field + ": expected at least 2 boundaries, got " + std::to_string(b.size()));
  const double t0 = knots.front(), t1 = knots.back();
  const double tol = 1e-9 * (t1 - t0);
  for (std::size_t i = 0; i < b.size(); ++i)
    if (!std::isfinite(b[i]) || (i > 0 && !(b[i] > b[i - 1])))
      throw InputError(field + "[" + std::to_string(i) + "] = " + std::to_string(b[i]) +
                       ": expected finite, strictly increasing times");
  if (std::abs(b.front() - t0) > tol || std::abs(b.back() - t1) > tol)
    throw InputError(field + ": span [" + std::to_string(b.front()) + ", " + std::to_string(b.back()) +
                     "], expected the motion's [" + std::to_string(t0) + ", " + std::to_string(t1) + "]");
  std::size_t j = 0;
  for (const double k : knots) {
    while (j < b.size() && b[j] < k - tol) ++j;
    if (j == b.size() || std::abs(b[j] - k) > tol)
      throw InputError(field + ": the knot t = " + std::to_string(k) +
                       " is not a boundary: an interval would straddle it (every knot of q and f~ must be a boundary)");
  }
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i + 1 < b.size(); ++i)
    out.emplace_back(i == 0 ? t0 : b[i], i + 2 == b.size() ? t1 : b[i + 1]);
  return out;
}

}  // namespace contacto
