// Problem size studies: exact interval counts through a refitted motion, timing, linear fits.
#include "contacto/study/scaling.hpp"

#include <algorithm>
#include <cmath>

#include "contacto/core/error.hpp"

namespace contacto::study {

ForceOptimizationInput withUniformIntervals(const ForceOptimizationInput& input, int spans, int intervals) {
  if (spans < 1 || intervals < spans || intervals % spans != 0)
    throw InputError("scaling: intervals (" + std::to_string(intervals) + ") must be a positive multiple of spans (" +
                     std::to_string(spans) + ")");
  const BSpline& q = input.motion;
  const double t0 = q.t0(), t1 = q.t1();
  const std::vector<double> times = denseTimes(t0, t1, 1000.0);
  Eigen::MatrixXd samples(q.dimension(), static_cast<Eigen::Index>(times.size()));
  Eigen::VectorXd v(q.dimension());
  for (std::size_t i = 0; i < times.size(); ++i) {
    q.evaluate(times[i], 0, v);
    samples.col(static_cast<Eigen::Index>(i)) = v;
  }
  const int degree = q.degree();
  ForceOptimizationInput out = input;
  out.motion = BSpline::fit(degree, BSpline::clampedUniformKnots(degree, spans + degree, t0, t1), times, samples);
  out.settings.force_control_points = spans + out.settings.force_degree;
  // Each of the `spans` common spans is cut into intervals / spans equal pieces (the 1e-9 margin
  // keeps ceil(span / max_length) from rounding up).
  out.settings.max_interval_length = (t1 - t0) / intervals * (1.0 + 1e-9);
  return out;
}

ScalingPoint measureScaling(const ForceOptimizationInput& input, const std::string& problem,
                            const FormulationCase& c, int repeats, const SolveLimits& limits) {
  ScalingPoint p;
  p.problem = problem;
  p.contact_points = static_cast<int>(input.contacts.pointCount());
  p.formulation = c;
  const ForceOptimizationInput in = withFormulation(withLimits(input, limits), c);
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const ForceOptimizationResult res = optimizeWithinWallTime(in, limits.wall_time_s);
    if (r == 0 || res.solve_time_s < p.solve_time_s) {
      p.status = res.solver.status;
      p.iterations = res.solver.iterations;
      p.variables = res.variables;
      p.constraints = res.constraints;
      p.intervals = static_cast<int>(res.intervals.size());
      p.setup_time_s = res.setup_time_s;
      p.solve_time_s = res.solve_time_s;
    }
    if (!nlp::isSolved(res.solver.status)) break;
  }
  p.time_per_iteration_s = p.solve_time_s / std::max(p.iterations, 1);
  return p;
}

LinearFit fitLine(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2) throw InputError("fitLine: expected two equally long series of >= 2 values");
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
    syy += y[i] * y[i];
  }
  const double d = n * sxx - sx * sx;
  if (!(std::abs(d) > 0.0)) throw NumericError("fitLine: all x values are equal");
  LinearFit f;
  f.slope = (n * sxy - sx * sy) / d;
  f.intercept = (sy - f.slope * sx) / n;
  const double ss_tot = syy - sy * sy / n;
  double ss_res = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = y[i] - (f.slope * x[i] + f.intercept);
    ss_res += e * e;
  }
  f.r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 1.0;
  return f;
}

LinearFit fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw InputError("fitPowerLaw: expected two equally long series");
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0.0) || !(y[i] > 0.0) || !std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw InputError("fitPowerLaw: every value must be finite and > 0, got (" + std::to_string(x[i]) + ", " +
                       std::to_string(y[i]) + ")");
    lx.push_back(std::log(x[i]));
    ly.push_back(std::log(y[i]));
  }
  return fitLine(lx, ly);
}

}  // namespace contacto::study
