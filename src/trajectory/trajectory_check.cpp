#include "contacto/trajectory/trajectory_check.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/joint_torques.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/poly/interval_minimum.hpp"

namespace contacto {

BSpline realTimeSpline(const BSpline& normalized, double duration) {
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw NumericError("realTimeSpline: duration " + std::to_string(duration) + ", expected finite > 0");
  std::vector<double> knots = normalized.knots();
  for (double& u : knots) u *= duration;
  return BSpline(normalized.degree(), std::move(knots), normalized.controlPoints());
}

TrajectorySample evaluateTrajectory(const Model& model, const FixedRoot& root, const TrajectoryContacts& contacts,
                                    const BSpline& q, const BSpline& ftilde, double duration, double t) {
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw NumericError("evaluateTrajectory: duration " + std::to_string(duration) + ", expected finite > 0");
  if (!(t >= 0.0 && t <= duration))
    throw NumericError("evaluateTrajectory: time " + std::to_string(t) + " outside [0, " + std::to_string(duration) + "]");
  const double s = std::min(1.0, t / duration);
  TrajectorySample out;
  out.t = t;
  out.q = q.evaluate(s);
  out.qd = q.evaluate(s, 1) / duration;
  out.qdd = q.evaluate(s, 2) / (duration * duration);
  Data<double> data(model);
  const Vector6<double> df = newtonEulerWrench(model, root, data, out.q, out.qd, out.qdd);
  const int k = static_cast<int>(contacts.points.size()), kf = contacts.root_points;
  out.points.resize(3, k);
  for (int i = 0; i < k; ++i) out.points.col(i) = pointPosition(model, data, contacts.points[static_cast<std::size_t>(i)]);
  Eigen::VectorXd f(3 * k);
  contacts.fed.forces(df, out.points.rightCols(k - kf), ftilde.evaluate(s), f);
  out.forces = Eigen::Map<const Eigen::Matrix3Xd>(f.data(), 3, k);
  out.tau.resize(model.nq());
  jointTorques(model, root, data, contacts.points, out.forces, out.tau);
  if (!out.tau.allFinite() || !out.forces.allFinite())
    throw NumericError("evaluateTrajectory: non-finite torques or forces at t = " + std::to_string(t));
  return out;
}

std::vector<int> driftCheckPoints(const ContactSurface& surface) {
  const Eigen::Index n = surface.pointCount();
  if (n < 3) throw InputError("surface '" + surface.name + "': a drift check needs at least 3 points");
  double best = -1.0;
  std::vector<int> idx{0, 1, 2};
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = a + 1; b < n; ++b)
      for (Eigen::Index c = b + 1; c < n; ++c) {
        const double area =
            (surface.points.col(b) - surface.points.col(a)).cross(surface.points.col(c) - surface.points.col(a)).norm();
        if (area > best) best = area, idx = {static_cast<int>(a), static_cast<int>(b), static_cast<int>(c)};
      }
  if (!(best > 1e-12)) throw InputError("surface '" + surface.name + "': its points are collinear");
  return idx;
}

namespace {

/// min and max of the polynomial c (coefficients in tau) on [a, b].
void polynomialRange(const Eigen::VectorXd& c, double a, double b, double& lo, double& hi) {
  const std::span<const double> cs(c.data(), static_cast<std::size_t>(c.size()));
  lo = poly::intervalMinimum(cs, a, b).value;
  const Eigen::VectorXd neg = -c;
  hi = -poly::intervalMinimum(std::span<const double>(neg.data(), static_cast<std::size_t>(neg.size())), a, b).value;
}

}  // namespace

TrajectoryCheck checkTrajectory(const Model& model, const FixedRoot& root, const ContactSet& contact_set,
                                const TrajectoryContacts& contacts, const BSpline& q, const BSpline& ftilde,
                                double duration, const std::vector<double>& times, const TrajectoryLimitSettings& limits) {
  TrajectoryCheck out;
  const int nq = model.nq(), p = q.degree();
  double worst_position = -1e300;
  const std::vector<double>& br = q.breakpoints();
  // Exact position and velocity extrema on every polynomial piece.
  for (std::size_t b = 0; b + 1 < br.size(); ++b) {
    const double mid = 0.5 * (br[b] + br[b + 1]), h = 0.5 * (br[b + 1] - br[b]);
    const Eigen::MatrixXd C = q.spanPolynomial(q.findSpan(mid), mid);  // nq x (p + 1), in s - mid
    for (int c = 0; c < nq; ++c) {
      const Eigen::VectorXd a = C.row(c).transpose();
      if (limits.positions) {
        const double lower = model.lowerLimits()[c], upper = model.upperLimits()[c];
        if (std::isfinite(lower) || std::isfinite(upper)) {
          double lo = 0.0, hi = 0.0;
          polynomialRange(a, -h, h, lo, hi);
          // Signed: the largest excursion beyond a limit (negative = the closest approach inside).
          const double v = std::max(std::isfinite(lower) ? lower - lo : -1e300, std::isfinite(upper) ? hi - upper : -1e300);
          if (v > worst_position) {
            worst_position = v;
            out.joint_limit_joint = model.jointNames()[c];
          }
        }
      }
      if (limits.velocities && p >= 1) {
        const double vmax = limits.velocity_scale * model.velocityLimits()[c];
        if (std::isfinite(vmax) && vmax > 0.0) {
          Eigen::VectorXd d(p);
          for (int j = 0; j < p; ++j) d[j] = (j + 1) * a[j + 1];
          double lo = 0.0, hi = 0.0;
          polynomialRange(d, -h, h, lo, hi);
          const double ratio = std::max(std::abs(lo), std::abs(hi)) / duration / vmax;
          if (ratio >= out.max_velocity_limit_ratio) {
            out.max_velocity_limit_ratio = ratio;
            out.velocity_joint = model.jointNames()[c];
          }
        }
      }
    }
  }
  out.max_joint_limit_violation = std::max(0.0, worst_position);
  out.min_joint_limit_margin = -worst_position;
  // Drift: three points of every non-root surface, relative to their position at t = 0.
  struct Held {
    std::string surface;
    LinkPoint point;
    Eigen::Vector3d start;
  };
  std::vector<Held> held;
  Data<double> data(model);
  forwardKinematics(model, root, data, q.evaluate(q.t0()));
  for (Eigen::Index s = 0; s < contact_set.surfaceCount(); ++s) {
    if (s == contact_set.rootIndex()) continue;
    const ContactSurface& surf = contact_set.surface(s);
    for (int i : driftCheckPoints(surf)) {
      const LinkPoint lp = model.linkPoint(surf.link, surf.points.col(i));
      held.push_back({surf.name, lp, pointPosition(model, data, lp)});
    }
  }
  for (double t : times) {
    const TrajectorySample x = evaluateTrajectory(model, root, contacts, q, ftilde, duration, t);
    ++out.samples;
    if (limits.torques)
      for (int c = 0; c < nq; ++c) {
        const double tmax = limits.torque_scale * model.effortLimits()[c];
        if (!std::isfinite(tmax) || !(tmax > 0.0)) continue;
        const double ratio = std::abs(x.tau[c]) / tmax;
        if (ratio >= out.max_torque_limit_ratio) {
          out.max_torque_limit_ratio = ratio;
          out.torque_joint = model.jointNames()[c];
          out.torque_time = t;
        }
      }
    if (!held.empty()) {
      forwardKinematics(model, root, data, x.q);
      for (const Held& h : held) {
        const double d = (pointPosition(model, data, h.point) - h.start).cwiseAbs().maxCoeff();
        if (d >= out.max_contact_drift_m) {
          out.max_contact_drift_m = d;
          out.drift_surface = h.surface;
        }
      }
    }
  }
  return out;
}

}  // namespace contacto
