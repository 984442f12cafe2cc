#include "contacto/motion/motion_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/motion/whole_body_ik.hpp"

namespace contacto {

namespace {

/// Acceleration errors below this [rad/s^2] always pass (a motion at rest has max |q''| = 0).
constexpr double kAccelerationFloor = 1e-3;
/// A span is split only if each half keeps at least this many samples (the least-squares fit
/// needs samples on every span: Schoenberg–Whitney).
constexpr int kMinSamplesPerHalfSpan = 3;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string timeText(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", t);
  return buf;
}

/// Second differences of the samples at i (step 1: i-1, i, i+1; step 2: i-2, i, i+2), non-uniform times.
double secondDifference(const std::vector<double>& t, const Eigen::MatrixXd& q, Eigen::Index row, std::size_t i,
                        std::size_t step) {
  const double h1 = t[i] - t[i - step], h2 = t[i + step] - t[i];
  const auto c = static_cast<Eigen::Index>(i), s = static_cast<Eigen::Index>(step);
  return 2.0 * ((q(row, c + s) - q(row, c)) / h2 - (q(row, c) - q(row, c - s)) / h1) / (h1 + h2);
}

/// Per-sample errors of one fit (normalized residual per sample, for the refinement) and the summary.
struct SampleErrors {
  MotionFitError summary;
  std::vector<double> normalized;  ///< max over criteria of error / tolerance, per sample
};

/// Data-side quantities computed once: base poses through FK, second differences and where they
/// are determined.
struct DataReference {
  std::vector<Eigen::Isometry3d> base;
  Eigen::MatrixXd acceleration;          ///< nq x N (step-1 second differences), valid where determined
  std::vector<std::vector<bool>> determined;  ///< [sample][joint]
  double max_acceleration = 0.0;
  int determined_samples = 0;
};

DataReference dataReference(const Model& model, const FixedRoot& root, const std::vector<double>& times,
                            const Eigen::MatrixXd& samples, const MotionFitTolerance& tol) {
  DataReference ref;
  const std::size_t N = times.size();
  Data<double> data(model);
  for (std::size_t i = 0; i < N; ++i) {
    forwardKinematics(model, root, data, samples.col(static_cast<Eigen::Index>(i)));
    ref.base.push_back(toIsometry(urdfRootPose(model, data)));
  }
  const Eigen::Index nq = samples.rows();
  ref.acceleration = Eigen::MatrixXd::Zero(nq, static_cast<Eigen::Index>(N));
  ref.determined.assign(N, std::vector<bool>(static_cast<std::size_t>(nq), false));
  if (tol.acceleration_tolerance <= 0 || N < 5) return ref;
  // First pass: second differences and their scale.
  for (std::size_t i = 2; i + 2 < N; ++i)
    for (Eigen::Index j = 0; j < nq; ++j) {
      const double a = secondDifference(times, samples, j, i, 1);
      ref.acceleration(j, static_cast<Eigen::Index>(i)) = a;
      ref.max_acceleration = std::max(ref.max_acceleration, std::abs(a));
    }
  // Determined where the step-h and step-2h differences agree to a quarter of the tolerance: the
  // truncation error of the step-h one is about a third of their difference, and noise in the data
  // (digits cut off) makes them disagree.
  const double tol_abs = std::max(tol.acceleration_tolerance * ref.max_acceleration, kAccelerationFloor);
  for (std::size_t i = 2; i + 2 < N; ++i) {
    bool any = false;
    for (Eigen::Index j = 0; j < nq; ++j) {
      const double a1 = ref.acceleration(j, static_cast<Eigen::Index>(i));
      const double a2 = secondDifference(times, samples, j, i, 2);
      const bool ok = std::abs(a1 - a2) <= 0.25 * tol_abs;
      ref.determined[i][static_cast<std::size_t>(j)] = ok;
      any = any || ok;
    }
    ref.determined_samples += any;
  }
  return ref;
}

SampleErrors sampleErrors(const Model& model, const FixedRoot& root, const std::vector<double>& times,
                          const Eigen::MatrixXd& samples, const BSpline& spline, const DataReference& ref,
                          const MotionFitTolerance& tol) {
  SampleErrors out;
  MotionFitError& e = out.summary;
  const std::size_t N = times.size();
  const Eigen::Index nq = samples.rows();
  out.normalized.assign(N, 0.0);
  Data<double> data(model);
  Eigen::VectorXd q(nq), qdd(nq);
  const double acc_tol = std::max(tol.acceleration_tolerance * ref.max_acceleration, kAccelerationFloor);
  e.max_data_acceleration = ref.max_acceleration;
  e.acceleration_samples = ref.determined_samples;
  for (std::size_t i = 0; i < N; ++i) {
    const double t = times[i];
    spline.evaluate(t, 0, q);
    double worst = 0.0;
    for (Eigen::Index j = 0; j < nq; ++j) {
      const double err = std::abs(q[j] - samples(j, static_cast<Eigen::Index>(i)));
      worst = std::max(worst, err / tol.joint_rad);
      if (err > e.max_joint_rad) {
        e.max_joint_rad = err;
        e.joint = model.jointNames()[static_cast<std::size_t>(j)];
        e.t_joint = t;
      }
    }
    forwardKinematics(model, root, data, q);
    const Eigen::Isometry3d base = toIsometry(urdfRootPose(model, data));
    const double dp = (base.translation() - ref.base[i].translation()).norm();
    const double da = rotationLog(base.linear() * ref.base[i].linear().transpose()).norm();
    worst = std::max({worst, dp / tol.base_m, da / tol.base_rad});
    if (dp > e.max_base_m) {
      e.max_base_m = dp;
      e.t_base_m = t;
    }
    if (da > e.max_base_rad) {
      e.max_base_rad = da;
      e.t_base_rad = t;
    }
    if (tol.acceleration_tolerance > 0 && i >= 2 && i + 2 < N) {
      spline.evaluate(t, 2, qdd);
      for (Eigen::Index j = 0; j < nq; ++j) {
        if (!ref.determined[i][static_cast<std::size_t>(j)]) continue;
        const double err = std::abs(qdd[j] - ref.acceleration(j, static_cast<Eigen::Index>(i)));
        worst = std::max(worst, err / acc_tol);
        if (err > e.max_acceleration_error) {
          e.max_acceleration_error = err;
          e.acceleration_joint = model.jointNames()[static_cast<std::size_t>(j)];
          e.t_acceleration = t;
        }
      }
    }
    out.normalized[i] = worst;
  }
  return out;
}

bool withinTolerance(const MotionFitError& e, const MotionFitTolerance& tol) {
  const double acc_tol = std::max(tol.acceleration_tolerance * e.max_data_acceleration, kAccelerationFloor);
  return e.max_joint_rad <= tol.joint_rad && e.max_base_m <= tol.base_m && e.max_base_rad <= tol.base_rad &&
         (tol.acceleration_tolerance <= 0 || e.max_acceleration_error <= acc_tol);
}

/// "joint X error E rad at t = T s" for the worst criterion (relative to its tolerance).
std::string worstText(const MotionFitError& e, const MotionFitTolerance& tol, double time_offset) {
  const double acc_tol = std::max(tol.acceleration_tolerance * e.max_data_acceleration, kAccelerationFloor);
  const double rj = e.max_joint_rad / tol.joint_rad, rp = e.max_base_m / tol.base_m, ra = e.max_base_rad / tol.base_rad;
  const double rc = tol.acceleration_tolerance > 0 ? e.max_acceleration_error / acc_tol : 0.0;
  const std::string joint = "joint '" + e.joint + "' error " + num(e.max_joint_rad) + " rad at t = " +
                            timeText(e.t_joint + time_offset) + " s";
  if (rj >= std::max({rp, ra, rc})) return joint;
  if (rc >= std::max(rp, ra))
    return "joint '" + e.acceleration_joint + "' acceleration error " + num(e.max_acceleration_error) +
           " rad/s^2 at t = " + timeText(e.t_acceleration + time_offset) + " s (tolerance " + num(acc_tol) +
           " rad/s^2, " + num(tol.acceleration_tolerance) + " of the data's max |q''| " +
           num(e.max_data_acceleration) + "); worst " + joint;
  if (rp >= ra)
    return "base position error " + num(e.max_base_m) + " m at t = " + timeText(e.t_base_m + time_offset) +
           " s; worst " + joint;
  return "base orientation error " + num(e.max_base_rad) + " rad at t = " + timeText(e.t_base_rad + time_offset) +
         " s; worst " + joint;
}

}  // namespace

bool MotionFit::within_tolerance(const MotionFitTolerance& tol) const { return withinTolerance(error, tol); }

MotionFitError motionFitError(const Model& model, const FixedRoot& root, const std::vector<double>& times,
                              const Eigen::MatrixXd& samples, const BSpline& spline) {
  const MotionFitTolerance tol;
  const DataReference ref = dataReference(model, root, times, samples, tol);
  return sampleErrors(model, root, times, samples, spline, ref, tol).summary;
}

MotionFit fitMotionSamples(const Model& model, const FixedRoot& root, const std::vector<double>& times,
                           const Eigen::MatrixXd& samples, const JointSplineOptions& options,
                           const MotionFitTolerance& tol, const std::string& source, double time_offset) {
  if (!(tol.joint_rad > 0 && tol.base_m > 0 && tol.base_rad > 0) || !std::isfinite(tol.joint_rad) ||
      !std::isfinite(tol.base_m) || !std::isfinite(tol.base_rad) || !std::isfinite(tol.acceleration_tolerance))
    throw InputError(source + ": fit tolerance: expected finite numbers > 0");
  if (tol.max_control_points < options.degree + 1)
    throw InputError(source + ": max_control_points = " + std::to_string(tol.max_control_points) +
                     ": expected at least degree + 1 = " + std::to_string(options.degree + 1));
  BSpline spline = fitJointSpline(times, samples, options);
  const DataReference ref = dataReference(model, root, times, samples, tol);
  SampleErrors errors = sampleErrors(model, root, times, samples, spline, ref, tol);
  MotionFit fit{spline, errors.summary, errors.summary, spline.numControlPoints(), 0};
  if (!tol.refine) return fit;
  const int p = spline.degree();
  while (!withinTolerance(errors.summary, tol)) {
    // Spans (distinct breakpoints) holding a sample out of tolerance are halved.
    const std::vector<double> breaks = fit.spline.breakpoints();
    std::vector<double> inserted;
    std::size_t i = 0;
    bool blocked = false;
    for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
      const double a = breaks[s], b = breaks[s + 1], mid = 0.5 * (a + b);
      double worst = 0.0;
      int left = 0, right = 0;
      for (; i < times.size() && (times[i] < b || s + 2 == breaks.size()); ++i) {
        worst = std::max(worst, errors.normalized[i]);
        (times[i] < mid ? left : right) += 1;
      }
      if (worst <= 1.0) continue;
      if (left < kMinSamplesPerHalfSpan || right < kMinSamplesPerHalfSpan) {
        blocked = true;
        continue;
      }
      inserted.push_back(mid);
    }
    const int ncp = fit.spline.numControlPoints() + static_cast<int>(inserted.size());
    const std::string worst = worstText(errors.summary, tol, time_offset);
    const std::string tolerance = "tolerance " + num(tol.joint_rad) + " rad, " + num(tol.base_m) + " m, " +
                                  num(tol.base_rad) + " rad (motion.csv.tolerance)";
    if (inserted.empty())
      throw InputError(source + ": the joint spline cannot reproduce the samples within the " + tolerance + ": " +
                       worst + " after " + std::to_string(fit.refinements) + " refinements (" +
                       std::to_string(fit.spline.numControlPoints()) + " control points); " +
                       (blocked ? "the spans there hold too few samples to be split (is the data smooth?)"
                                : "no span can be refined"));
    if (ncp > tol.max_control_points)
      throw InputError(source + ": the joint spline cannot reproduce the samples within the " + tolerance + ": " +
                       worst + " with " + std::to_string(fit.spline.numControlPoints()) +
                       " control points; refining further needs " + std::to_string(ncp) + " > the cap of " +
                       std::to_string(tol.max_control_points) + " (motion.csv.max_control_points)");
    std::vector<double> knots = fit.spline.knots();
    knots.insert(knots.end(), inserted.begin(), inserted.end());
    std::sort(knots.begin(), knots.end());
    try {
      fit.spline = BSpline::fit(p, std::move(knots), times, samples, options.smoothing);
    } catch (const InputError& e) {
      throw InputError(source + ": refining the joint spline for " + worst + ": " + e.what());
    }
    ++fit.refinements;
    errors = sampleErrors(model, root, times, samples, fit.spline, ref, tol);
    fit.error = errors.summary;
  }
  return fit;
}

}  // namespace contacto
