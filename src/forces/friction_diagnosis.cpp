#include "contacto/forces/friction_diagnosis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "contacto/core/error.hpp"
#include "contacto/forces/intervals.hpp"

namespace contacto {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// Evaluates mu*(t): contacts and d_f from the exact evaluator (zero f~: d_f depends on q only).
class InstantEvaluator {
 public:
  InstantEvaluator(const ForceOptimizationInput& input, const InstantFrictionSettings& settings)
      : evaluator_(input, zeroForceSpline(input)), solver_(settings) {}

  InstantDiagnosis operator()(double t) {
    evaluator_.evaluate(t, sample_);
    const auto k = static_cast<Eigen::Index>(sample_.points.size());
    contacts_.positions.resize(3, k);
    contacts_.normals.resize(3, k);
    contacts_.friction_scale.resize(k);
    double mu_max = 0.0;
    for (const PointSample& p : sample_.points) mu_max = std::max(mu_max, p.mu);
    for (Eigen::Index i = 0; i < k; ++i) {
      const PointSample& p = sample_.points[static_cast<std::size_t>(i)];
      contacts_.positions.col(i) = p.position;
      contacts_.normals.col(i) = p.normal_inward;
      contacts_.friction_scale[i] = p.mu / mu_max;
    }
    const InstantFrictionResult& r = solver_.solve(contacts_, sample_.wrench_df);
    steps_ += r.pivots;
    lps_ += r.rounds;
    return InstantDiagnosis{t, r.mu, r.lower, r.status, false};
  }
  long steps() const { return steps_; }
  long lps() const { return lps_; }

 private:
  static BSpline zeroForceSpline(const ForceOptimizationInput& input) {
    const int dim = static_cast<int>(input.contacts.reducedDimension());
    const int p = input.settings.force_degree, n = input.settings.force_control_points;
    return BSpline(p, BSpline::clampedUniformKnots(p, n, input.motion.t0(), input.motion.t1()),
                   Eigen::MatrixXd::Zero(dim, n));
  }
  ForceEvaluator evaluator_;
  InstantFrictionSolver solver_;
  ForceSample sample_;
  InstantContacts contacts_;
  long steps_ = 0, lps_ = 0;
};

/// The optimization's constraint intervals (same rule as the force problem's setup).
std::vector<std::pair<double, double>> problemIntervals(const ForceOptimizationInput& input) {
  const ForceProblemSettings& s = input.settings;
  const std::vector<double> force_breaks = [&] {
    const auto knots = BSpline::clampedUniformKnots(s.force_degree, s.force_control_points, input.motion.t0(),
                                                    input.motion.t1());
    std::vector<double> b;
    for (double k : knots)
      if (b.empty() || k > b.back()) b.push_back(k);
    return b;
  }();
  const std::vector<double> breaks = mergeBreakpoints({input.motion.breakpoints(), force_breaks});
  return s.interval_boundaries.empty() ? subdivideIntervals(breaks, s.max_interval_length)
                                       : fixedIntervals(s.interval_boundaries, breaks);
}

bool larger(const InstantDiagnosis& a, const InstantDiagnosis& b) { return a.mu > b.mu; }

}  // namespace

FrictionDiagnosis diagnoseFriction(const ForceOptimizationInput& input, const std::vector<double>& times,
                                   const FrictionDiagnosisSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  const double t0 = input.motion.t0(), t1 = input.motion.t1();
  for (std::size_t i = 0; i < times.size(); ++i)
    if (!(times[i] >= t0 && times[i] <= t1) || (i > 0 && !(times[i] > times[i - 1])))
      throw InputError("diagnoseFriction: times must increase inside the motion [" + std::to_string(t0) + ", " +
                       std::to_string(t1) + "]");
  FrictionDiagnosis out;
  for (const ContactSurface& s : input.contacts.surfaces()) out.scenario_mu = std::max(out.scenario_mu, s.mu);
  InstantEvaluator evaluate(input, settings.instant);

  // Every given time and every interval end, in time order.
  std::vector<double> grid = times;
  const auto intervals = problemIntervals(input);
  for (const auto& [a, b] : intervals) {
    grid.push_back(a);
    grid.push_back(b);
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end(), [](double a, double b) { return std::abs(a - b) <= 1e-12; }),
             grid.end());
  std::vector<InstantDiagnosis> sampled;
  sampled.reserve(grid.size());
  for (double t : grid) sampled.push_back(evaluate(t));

  // Interior local maxima of mu*(t) on each interval: golden-section search between the
  // neighbouring grid points (mu* is continuous where forces exist; where it is infinite, the
  // grid point itself is reported).
  std::vector<InstantDiagnosis> refined;
  std::size_t first = 0;
  for (const auto& [a, b] : intervals) {
    while (first < sampled.size() && sampled[first].t < a - 1e-12) ++first;
    for (std::size_t i = first + 1; i + 1 < sampled.size() && sampled[i + 1].t <= b + 1e-12; ++i) {
      const InstantDiagnosis &l = sampled[i - 1], &m = sampled[i], &r = sampled[i + 1];
      if (!std::isfinite(m.mu) || !(m.mu >= l.mu && m.mu >= r.mu) || (m.mu == l.mu && m.mu == r.mu)) continue;
      constexpr double kGolden = 0.6180339887498949;
      double lo = l.t, hi = r.t;
      double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
      InstantDiagnosis f1 = evaluate(x1), f2 = evaluate(x2), best = m;
      while (hi - lo > settings.time_tolerance) {
        if (f1.mu > best.mu) best = f1;
        if (f2.mu > best.mu) best = f2;
        if (f1.mu >= f2.mu) {
          hi = x2;
          x2 = x1;
          f2 = f1;
          x1 = hi - kGolden * (hi - lo);
          f1 = evaluate(x1);
        } else {
          lo = x1;
          x1 = x2;
          f1 = f2;
          x2 = lo + kGolden * (hi - lo);
          f2 = evaluate(x2);
        }
      }
      if (f1.mu > best.mu) best = f1;
      if (f2.mu > best.mu) best = f2;
      if (best.t != m.t) {
        best.refined = true;
        refined.push_back(best);
      }
    }
  }
  out.instants = sampled;
  out.instants.insert(out.instants.end(), refined.begin(), refined.end());
  std::sort(out.instants.begin(), out.instants.end(),
            [](const InstantDiagnosis& a, const InstantDiagnosis& b) { return a.t < b.t; });

  // Summary: the largest mu*, feasibility at the scenario's mu, the worst run of infeasible instants.
  std::vector<InstantDiagnosis> run_worst;  // the worst instant of every run of infeasible instants
  bool in_run = false;
  for (const InstantDiagnosis& d : out.instants) {
    if (d.mu > out.max_instant_mu || (std::isinf(d.mu) && !std::isinf(out.max_instant_mu))) {
      out.max_instant_mu = d.mu;
      out.t_max_instant_mu = d.t;
    }
    if (d.status == InstantFrictionStatus::NoForces) out.forces_exist = false;
    if (d.status == InstantFrictionStatus::NotConverged) ++out.not_converged_instants;
    // Infeasible when the certified lower bound exceeds the scenario's mu (the bracket is
    // relative_tolerance wide: an instant whose bracket straddles mu counts as feasible).
    const bool infeasible = d.lower > out.scenario_mu;
    if (infeasible) {
      if (out.infeasible_instants == 0) out.first_infeasible_t = d.t;
      ++out.infeasible_instants;
      if (!in_run || larger(d, run_worst.back())) {
        if (in_run) run_worst.back() = d;
        else run_worst.push_back(d);
      }
    }
    in_run = infeasible;
  }
  out.per_instant_feasible = out.infeasible_instants == 0;
  std::stable_sort(run_worst.begin(), run_worst.end(), larger);
  for (std::size_t i = 0; i < run_worst.size() && static_cast<int>(i) < settings.worst_instants; ++i)
    out.worst_instants.push_back(run_worst[i].t);
  // f~ with as many spans as the motion (the held-out sway solved that way).
  const int motion_spans = input.motion.numControlPoints() - input.motion.degree();
  out.suggested_control_points = std::max(input.settings.force_control_points + 1,
                                          motion_spans + input.settings.force_degree);
  out.simplex_pivots = evaluate.steps();
  out.linear_programs = evaluate.lps();
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.advice = diagnosisAdvice(out, input, false);
  return out;
}

std::string diagnosisAdvice(const FrictionDiagnosis& d, const ForceOptimizationInput& input, bool solved) {
  (void)input;
  const std::string mu = fmt("%.4g", d.scenario_mu);
  if (!d.forces_exist) {
    // The worst instants of an infinite run: report where forces stop existing.
    double t_none = d.first_infeasible_t;
    for (const InstantDiagnosis& i : d.instants)
      if (i.status == InstantFrictionStatus::NoForces) {
        t_none = i.t;
        break;
      }
    return "the motion itself is infeasible at t = " + fmt("%.3f", t_none) +
           " s: no contact forces can balance it, whatever the friction (its wrench d_f is outside the contacts' "
           "unilateral cone: the centre of pressure leaves the support or a contact would have to pull)";
  }
  if (!d.per_instant_feasible)
    return "the motion itself is infeasible at t = " + fmt("%.3f", d.worst_instants.empty() ? d.first_infeasible_t
                                                                                               : d.worst_instants.front()) +
           " s: no contact forces can balance it within the friction cones (it needs mu >= " +
           fmt("%.4g", d.max_instant_mu) + " at t = " + fmt("%.3f", d.t_max_instant_mu) + " s, the contacts have mu = " +
           mu + ")";
  const std::string needs = "every instant is feasible (needs mu >= " + fmt("%.4g", d.max_instant_mu) + " at t = " +
                            fmt("%.3f", d.t_max_instant_mu) + " s; the contacts have mu = " + mu + ")";
  if (solved) return needs;
  return needs + "; the force splines are too coarse: try forces.control_points >= " +
         std::to_string(d.suggested_control_points) + ", knots aligned with the motion's";
}

}  // namespace contacto
