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

}  // namespace contacto
