#pragma once
/// \file
/// Constraint intervals (paper Sec. IV, eq. 14): [t0, t1] cut at the union of the breakpoints of
/// every spline involved (motion q and force f~), each piece subdivided into equal parts no longer
/// than a maximum length. An interval thus never straddles a knot, so every spline is a single
/// polynomial on it and its Taylor expansion is exact.
#include <utility>
#include <vector>

namespace contacto {

/// Sorted union of breakpoint lists sharing the same end points, values closer than
/// 1e-13 (t1 - t0) merged (knots computed by different formulas may differ by an ulp).
/// InputError if a list is empty, unsorted, or the end points disagree.
std::vector<double> mergeBreakpoints(const std::vector<std::vector<double>>& breakpoint_lists);

/// Intervals between consecutive breakpoints, each split into ceil(length / max_length) equal
/// pieces. InputError if max_length is not finite and > 0 or there are fewer than 2 breakpoints.
std::vector<std::pair<double, double>> subdivideIntervals(const std::vector<double>& breakpoints, double max_length);

/// Intervals between user-given boundaries (settings.interval_boundaries). InputError naming the
/// field unless the boundaries start and end with the knots' end points and every knot is a
/// boundary (within 1e-9 (t1 - t0)), so that no interval straddles a knot.
std::vector<std::pair<double, double>> fixedIntervals(const std::vector<double>& boundaries,
                                                      const std::vector<double>& knots);

}  // namespace contacto
