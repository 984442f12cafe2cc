#include "contacto/io/check_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>

#include "contacto/core/error.hpp"
#include "contacto/io/json_file.hpp"
#include "contacto/io/scenario_tracking.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/poly/interval_minimum.hpp"
#include "contacto/trajectory/trajectory_check.hpp"

namespace contacto::io {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double reportNumber(const nlohmann::json& obj, const std::string& key, const std::string& file, const std::string& path) {
  const nlohmann::json& v = requireField(obj, key, file, path);
  if (v.is_null()) return kInf;  // report.json writes a non-finite value as null
  if (!v.is_number()) throw InputError(file + ": " + path + "." + key + ": expected a number");
  return v.get<double>();
}

const nlohmann::json& reportMap(const nlohmann::json& obj, const std::string& key, const std::string& file,
                                const std::string& path) {
  const nlohmann::json& v = requireField(obj, key, file, path);
  if (!v.is_object()) throw InputError(file + ": " + (path.empty() ? key : path + "." + key) + ": expected a map");
  return v;
}

/// min and max of the polynomial c (coefficients in tau) on [a, b], exactly (poly::intervalMinimum).
void polynomialRange(const Eigen::VectorXd& c, double a, double b, double& lo, double& hi) {
  lo = poly::intervalMinimum(std::span<const double>(c.data(), static_cast<std::size_t>(c.size())), a, b).value;
  const Eigen::VectorXd neg = -c;
  hi = -poly::intervalMinimum(std::span<const double>(neg.data(), static_cast<std::size_t>(neg.size())), a, b).value;
}

/// Position-limit excursion (signed: > 0 beyond a limit) and velocity ratio of the real-time
/// motion spline, exact on every polynomial piece.
struct LimitExtremes {
  double excursion = -kInf, velocity_ratio = 0.0;
  std::string excursion_joint, velocity_joint;
};

LimitExtremes limitExtremes(const Model& model, const BSpline& q, const OptimizedMotionParams& p) {
  LimitExtremes out;
  const std::vector<double>& br = q.breakpoints();
  for (std::size_t b = 0; b + 1 < br.size(); ++b) {
    const double mid = 0.5 * (br[b] + br[b + 1]), h = 0.5 * (br[b + 1] - br[b]);
    const Eigen::MatrixXd C = q.spanPolynomial(q.findSpan(mid), mid);
    for (int c = 0; c < model.nq(); ++c) {
      const Eigen::VectorXd a = C.row(c).transpose();
      const double lower = model.lowerLimits()[c], upper = model.upperLimits()[c];
      if (p.position_limits && (std::isfinite(lower) || std::isfinite(upper))) {
        double lo = 0.0, hi = 0.0;
        polynomialRange(a, -h, h, lo, hi);
        const double v = std::max(std::isfinite(lower) ? lower - lo : -kInf, std::isfinite(upper) ? hi - upper : -kInf);
        if (v > out.excursion) out.excursion = v, out.excursion_joint = model.jointNames()[c];
      }
      const double vmax = p.velocity_scale * model.velocityLimits()[c];
      if (p.velocity_limits && std::isfinite(vmax) && vmax > 0.0 && a.size() > 1) {
        Eigen::VectorXd d(a.size() - 1);
        for (Eigen::Index j = 0; j + 1 < a.size(); ++j) d[j] = static_cast<double>(j + 1) * a[j + 1];
        double lo = 0.0, hi = 0.0;
        polynomialRange(d, -h, h, lo, hi);
        const double ratio = std::max(std::abs(lo), std::abs(hi)) / vmax;
        if (ratio >= out.velocity_ratio) out.velocity_ratio = ratio, out.velocity_joint = model.jointNames()[c];
      }
    }
  }
  return out;
}

/// The torque limit of every coordinate (scale * URDF effort), inf when not enforced or absent.
Eigen::VectorXd torqueLimits(const Model& model, const OptimizedMotionParams& p) {
  Eigen::VectorXd lim = Eigen::VectorXd::Constant(model.nq(), kInf);
  if (!p.torque_limits) return lim;
  for (int c = 0; c < model.nq(); ++c) {
    const double t = p.torque_scale * model.effortLimits()[c];
    if (std::isfinite(t) && t > 0.0) lim[c] = t;
  }
  return lim;
}

double maxRatio(const Eigen::VectorXd& tau, const Eigen::VectorXd& limits) {
  double r = 0.0;
  for (Eigen::Index c = 0; c < tau.size(); ++c)
    if (std::isfinite(limits[c])) r = std::max(r, std::abs(tau[c]) / limits[c]);
  return r;
}

std::string format(const char* fmt, double a, double b) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

void urdfInverseDynamics(const Model& model, const FixedRoot& root, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                         const Eigen::VectorXd& qdd, const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& forces,
                         const std::vector<std::size_t>& point_bodies, Eigen::VectorXd& tau,
                         Eigen::Matrix<double, 6, 1>* root_residual) {
  if (points.cols() != forces.cols() || static_cast<std::size_t>(points.cols()) != point_bodies.size())
    throw LogicError("urdfInverseDynamics: points, forces and their bodies differ in number");
  // The body motion (pose, twist, spatial acceleration at the world origin) from the kinematics;
  // what follows uses only the URDF tree, not the fixed root's traversal.
  Data<double> d(model);
  forwardKinematics(model, root, d, q, qd, qdd);
  const std::size_t nb = model.nbodies();
  const Eigen::Vector3d g = model.gravity();
  // Per body: the wrench [F; M about the origin] it needs beyond gravity, minus its contact forces.
  std::vector<Eigen::Vector3d> F(nb, Eigen::Vector3d::Zero()), M(nb, Eigen::Vector3d::Zero());
  for (std::size_t b = 0; b < nb; ++b) {
    const Body& body = model.bodies()[b];
    const Eigen::Vector3d& w = d.angular_velocity[b];
    const Eigen::Vector3d& wd = d.angular_acceleration[b];
    const Eigen::Vector3d c = d.com[b];
    // Classical acceleration of the body point at c from the spatial quantities at the origin.
    const Eigen::Vector3d vc = d.linear_velocity[b] + w.cross(c);
    const Eigen::Vector3d ac = d.linear_acceleration[b] + wd.cross(c) + w.cross(vc);
    const Eigen::Matrix3d Iw = d.rotation[b] * body.inertia * d.rotation[b].transpose();
    F[b] = body.mass * (ac - g);
    M[b] = c.cross(F[b]) + Iw * wd + w.cross(Iw * w);
  }
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    const std::size_t b = point_bodies[static_cast<std::size_t>(k)];
    F[b] -= forces.col(k);
    M[b] -= points.col(k).cross(forces.col(k));
  }
  // URDF subtrees: children before parents (depth order from body 0, the URDF root).
  std::vector<int> parentEdge(nb, -1);
  for (std::size_t e = 0; e < model.edges().size(); ++e) parentEdge[model.edges()[e].child_body] = static_cast<int>(e);
  std::vector<int> depth(nb, -1);
  depth[0] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t b = 0; b < nb; ++b)
      if (depth[b] < 0 && parentEdge[b] >= 0) {
        const int p = depth[model.edges()[static_cast<std::size_t>(parentEdge[b])].parent_body];
        if (p >= 0) depth[b] = p + 1, changed = true;
      }
  }
  std::vector<std::size_t> order(nb);
  for (std::size_t b = 0; b < nb; ++b) order[b] = b;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a] > depth[b]; });
  tau = Eigen::VectorXd::Zero(model.nq());
  for (std::size_t b : order) {
    if (parentEdge[b] < 0) continue;
    const Edge& e = model.edges()[static_cast<std::size_t>(parentEdge[b])];
    // The joint frame is the child body frame turned about (or moved along) the axis: the axis in
    // the world is R_child * axis, through the child body's origin.
    const Eigen::Vector3d a = d.rotation[b] * e.axis;
    const Eigen::Vector3d o = d.translation[b];
    const double t = e.prismatic ? a.dot(F[b]) : a.dot(M[b] - o.cross(F[b]));
    tau[e.coordinate] += e.scale * t;  // a mimic joint's torque acts on its master coordinate
    F[e.parent_body] += F[b];
    M[e.parent_body] += M[b];
  }
  if (root_residual) {
    root_residual->head<3>() = F[0];
    root_residual->tail<3>() = M[0];
  }
}

void checkTrajectoryOutputs(const TrajectoryCheckInput& in, const std::function<void(CheckRow, bool)>& add,
                            const TrajectoryCheckTolerances& tol) {
  const Scenario& sc = *in.scenario;
  const ForceOptimizationInput& input = *in.input;
  const Model& model = *input.model;
  const OptimizedMotionParams& p = sc.motion.optimized;
  const std::string& rp = in.report_file;
  const nlohmann::json& report = *in.report;
  const nlohmann::json& rdc = reportMap(report, "dense_check", rp, "");
  const double weight = model.weight();
  const FixedRoot root(model, input.root_link, input.root_pose);
  const BSpline& motion = input.motion;
  const int nq = model.nq();

  const auto agreement = [&](const std::string& what, double diff, double limit) {
    CheckRow row{what, kNaN, kNaN, diff, limit, "ok", diff <= limit};
    if (!row.ok) row.verdict = format("differs from the recomputation by %.3g (limit %.3g)", diff, limit);
    add(row, true);
  };
  /// A report.json number against its recomputation (and the CSV's, which may only be less
  /// extreme), then against its limit. upper: the value must stay <= limit.
  const auto quantity = [&](const std::string& what, const char* key, double recomputed, double from_csv,
                            double limit, double tolerance, bool upper = true) {
    CheckRow row{what, reportNumber(rdc, key, rp, "dense_check"), recomputed, from_csv, limit, "ok", true};
    const bool same = row.reported == recomputed || std::abs(row.reported - recomputed) <= tolerance;
    const bool csvInside = std::isnan(from_csv) || (upper ? from_csv <= recomputed + tolerance : from_csv >= recomputed - tolerance);
    const bool within = std::isnan(limit) || (upper ? recomputed <= limit : recomputed >= limit);
    std::string verdict;
    const auto also = [&](const std::string& v) { verdict += (verdict.empty() ? "" : "; ") + v; };
    if (!within) also(format("violates the limit (%.6g vs %.6g)", recomputed, limit));
    if (!same)
      also(format("report.json disagrees with the recomputation (by %.3g, tolerance %.3g)", std::abs(row.reported - recomputed),
                  tolerance));
    if (!csvInside) also("the CSV files are more extreme than the dense recomputation");
    if (verdict.empty()) {
      add(row, false);
      return;
    }
    row.ok = false;
    row.verdict = verdict;
    // A disagreement makes the files inconsistent; a violation alone makes the solution invalid.
    add(row, !same || !csvInside);
  };

  // ---- torques.csv against the inverse dynamics, from forces.csv's points and forces ----
  const fs::path torquesFile = in.dir / "torques.csv";
  if (!in.torques) throw InputError(torquesFile.string() + ": missing (an optimized motion's output has its joint torques)");
  const CsvTable& torques = *in.torques;
  std::vector<std::string> columns{"t"};
  for (const std::string& j : model.jointNames()) columns.push_back(j);
  if (torques.columns != columns)
    throw InputError(torquesFile.string() + ": the columns are not t and the robot's " + std::to_string(nq) +
                     " joints in URDF order (" + columns[1] + ", ...)");
  if (torques.values.rows() != static_cast<Eigen::Index>(in.times.size()))
    throw InputError(torquesFile.string() + ": " + std::to_string(torques.values.rows()) + " rows, expected " +
                     std::to_string(in.times.size()) + " (the output times)");
  // Contact points in forces.csv's column order (ContactSet surface order, file order: sampleOutputs).
  const ContactSet& contacts = input.contacts;
  std::vector<std::size_t> pointBodies;
  for (Eigen::Index s = 0; s < contacts.surfaceCount(); ++s) {
    const ContactSurface& surf = contacts.surface(s);
    for (Eigen::Index i = 0; i < surf.pointCount(); ++i)
      pointBodies.push_back(model.links()[model.linkIndex(surf.link)].body);
  }
  const Eigen::Index k = static_cast<Eigen::Index>(pointBodies.size());
  if (in.forces->values.cols() != 1 + 9 * k)
    throw LogicError("checkTrajectoryOutputs: forces.csv does not have 9 columns per contact point");
  const Eigen::VectorXd limits = torqueLimits(model, p);
  Eigen::Matrix3Xd points(3, k), forces(3, k);
  Eigen::VectorXd tau;
  Eigen::Matrix<double, 6, 1> residual;
  double torqueDiff = 0.0, timeDiff = 0.0, csvRatio = 0.0, denseRatio = 0.0, idResidual = 0.0;
  for (Eigen::Index r = 0; r < torques.values.rows(); ++r) {
    const double t = in.times[static_cast<std::size_t>(r)];
    timeDiff = std::max(timeDiff, std::abs(torques.values(r, 0) - t));
    for (Eigen::Index j = 0; j < k; ++j) {
      points.col(j) = in.forces->values.row(r).segment<3>(1 + 9 * j).transpose();
      forces.col(j) = in.forces->values.row(r).segment<3>(4 + 9 * j).transpose();
    }
    urdfInverseDynamics(model, root, motion.evaluate(t), motion.evaluate(t, 1), motion.evaluate(t, 2), points, forces,
                        pointBodies, tau, &residual);
    const Eigen::VectorXd fromFile = torques.values.row(r).tail(nq).transpose();
    torqueDiff = std::max(torqueDiff, (fromFile - tau).cwiseAbs().maxCoeff());
    idResidual = std::max(idResidual, residual.cwiseAbs().maxCoeff());
    csvRatio = std::max(csvRatio, maxRatio(fromFile, limits));
    denseRatio = std::max(denseRatio, maxRatio(tau, limits));
  }
  // The interval boundaries (the solve's dense times beyond the output times): forces from f~.
  ForceSample fs;
  for (const auto& [a, b] : in.intervals)
    for (double t : {a, b}) {
      in.evaluator->evaluate(t, fs);
      for (Eigen::Index j = 0; j < k; ++j) {
        points.col(j) = fs.points[static_cast<std::size_t>(j)].position;
        forces.col(j) = fs.points[static_cast<std::size_t>(j)].force;
      }
      urdfInverseDynamics(model, root, motion.evaluate(t), motion.evaluate(t, 1), motion.evaluate(t, 2), points, forces,
                          pointBodies, tau, &residual);
      idResidual = std::max(idResidual, residual.cwiseAbs().maxCoeff());
      denseRatio = std::max(denseRatio, maxRatio(tau, limits));
    }
  agreement("torques.csv sample times [s]", timeDiff, 1e-12 * std::max(1.0, motion.t1()));
  agreement("torques.csv vs URDF inverse dynamics [N m]", torqueDiff, tol.torque_relative * weight);
  // The root rows of the same inverse dynamics: Newton–Euler of the forces (a second route to the
  // force check's FED residual, through the URDF tree).
  agreement("inverse dynamics root residual [N, N m]", idResidual, 1e-9 * weight);
  quantity("max torque ratio |tau| / limit", "max_torque_limit_ratio", p.torque_limits ? denseRatio : 0.0,
           p.torque_limits ? csvRatio : kNaN, tol.ratio_limit, tol.ratio);

  // ---- joint position and velocity limits: exact per polynomial piece ----
  const LimitExtremes lim = limitExtremes(model, motion, p);
  const double violation = std::max(0.0, lim.excursion);
  quantity("max joint limit violation [rad]", "max_joint_limit_violation", violation, kNaN, tol.joint_limit, tol.length);
  quantity("max velocity ratio |q'| / limit", "max_velocity_limit_ratio", lim.velocity_ratio, kNaN, tol.ratio_limit,
           tol.ratio);

  // ---- drift of the non-root surfaces: the three points the solve holds, by forward kinematics
  // of the motion at the dense times, and from forces.csv's positions at the output times ----
  Data<double> d(model);
  forwardKinematics(model, root, d, motion.evaluate(motion.t0()));
  struct Held {
    LinkPoint point;
    Eigen::Vector3d start;
    Eigen::Index column;  // of its position in forces.csv
  };
  std::vector<Held> held;
  for (Eigen::Index s = 0; s < contacts.surfaceCount(); ++s) {
    if (s == contacts.rootIndex()) continue;
    const ContactSurface& surf = contacts.surface(s);
    for (int i : driftCheckPoints(surf)) {
      const LinkPoint lp = model.linkPoint(surf.link, surf.points.col(i));
      held.push_back({lp, pointPosition(model, d, lp), 1 + 9 * (contacts.pointOffset(s) + i)});
    }
  }
  double denseDrift = 0.0;
  if (!held.empty()) {
    double csvDrift = 0.0;
    std::vector<double> dense = in.times;
    for (const auto& [a, b] : in.intervals) dense.push_back(a), dense.push_back(b);
    for (double t : dense) {
      forwardKinematics(model, root, d, motion.evaluate(t));
      for (const Held& h : held) denseDrift = std::max(denseDrift, (pointPosition(model, d, h.point) - h.start).cwiseAbs().maxCoeff());
    }
    for (Eigen::Index r = 0; r < in.forces->values.rows(); ++r)
      for (const Held& h : held)
        csvDrift = std::max(csvDrift, (in.forces->values.row(r).segment<3>(h.column) -
                                       in.forces->values.row(0).segment<3>(h.column))
                                          .cwiseAbs()
                                          .maxCoeff());
    quantity("max contact drift [m]", "max_contact_drift_m", denseDrift, csvDrift,
             p.contact_drift * (1.0 + tol.drift_relative), tol.length);
    // Every point of the non-root surfaces (forces.csv): information, not a limit — the rows hold
    // three points per surface, and a fourth corner may move up to three times as far.
    double everyPoint = 0.0;
    for (Eigen::Index s = 0; s < contacts.surfaceCount(); ++s) {
      if (s == contacts.rootIndex()) continue;
      for (Eigen::Index i = 0; i < contacts.surface(s).pointCount(); ++i) {
        const Eigen::Index col = 1 + 9 * (contacts.pointOffset(s) + i);
        for (Eigen::Index r = 0; r < in.forces->values.rows(); ++r)
          everyPoint = std::max(everyPoint, (in.forces->values.row(r).segment<3>(col) - in.forces->values.row(0).segment<3>(col))
                                                .cwiseAbs()
                                                .maxCoeff());
      }
    }
    add(CheckRow{"drift of every surface point (CSV) [m]", kNaN, kNaN, everyPoint, kNaN,
                 "info: 3 points per surface are held", true},
        false);
  }

  // ---- the CoM goal, com.csv, the duration, trajectory_passed ----
  forwardKinematics(model, root, d, motion.evaluate(motion.t0()));
  const Eigen::Vector3d comStart = centerOfMass(model, d);
  forwardKinematics(model, root, d, motion.evaluate(motion.t1()));
  const double comError = (centerOfMass(model, d) - comStart - p.com_offset).cwiseAbs().maxCoeff();
  quantity("CoM goal error [m]", "com_goal_error_m", comError, kNaN, p.com_tolerance + tol.com_relaxation, tol.length);
  const fs::path comFile = in.dir / "com.csv";
  const CsvTable com = readCsv(comFile);
  if (com.columns != std::vector<std::string>{"t", "com.x", "com.y", "com.z"} ||
      com.values.rows() != static_cast<Eigen::Index>(in.times.size()))
    throw InputError(comFile.string() + ": expected the columns t, com.x, com.y, com.z and one row per output time (" +
                     std::to_string(in.times.size()) + ")");
  double comDiff = 0.0;
  for (Eigen::Index r = 0; r < com.values.rows(); ++r) {
    const double t = in.times[static_cast<std::size_t>(r)];
    forwardKinematics(model, root, d, motion.evaluate(t));
    comDiff = std::max({comDiff, std::abs(com.values(r, 0) - t),
                        (com.values.row(r).tail<3>().transpose() - centerOfMass(model, d)).cwiseAbs().maxCoeff()});
  }
  agreement("com.csv vs forward kinematics [m]", comDiff, tol.length);

  const nlohmann::json& rm = reportMap(report, "motion", rp, "");
  const double duration = reportNumber(rm, "optimized_duration_s", rp, "motion");
  const double T = motion.t1() - motion.t0();
  agreement("report.json optimized_duration_s [s]", std::abs(duration - T), 1e-12 * std::max(1.0, T));
  const nlohmann::json& free = requireField(rm, "duration_free", rp, "motion");
  if (!free.is_boolean()) throw InputError(rp + ": motion.duration_free: expected true or false");
  if (free.get<bool>() != p.duration_free)
    throw InputError(rp + ": motion.duration_free: " + (free.get<bool>() ? "true" : "false") +
                     ", but the scenario's motion.optimized.duration is " + (p.duration_free ? "free" : "fixed"));
  if (!free.get<bool>())
    agreement("duration vs the scenario's (fixed) [s]", std::abs(T - p.duration), 1e-12 * std::max(1.0, T));
  else  // IPOPT keeps T within its bounds up to the bound relaxation (1e-8 relative)
    agreement("duration outside the scenario's [min, max] [s]",
              std::max({0.0, p.duration_min - T, T - p.duration_max}), 1e-8 * std::max(1.0, T));

  // The torque limits the figure draws (report.json trajectory.torque_limits_nm) are the model's.
  const nlohmann::json& rt = reportMap(report, "trajectory", rp, "");
  const nlohmann::json& listed = reportMap(rt, "torque_limits_nm", rp, "trajectory");
  double limitDiff = 0.0, largest = 1.0;
  std::size_t finite = 0;
  for (int c = 0; c < nq; ++c) {
    if (!std::isfinite(limits[c])) continue;
    ++finite;
    largest = std::max(largest, limits[c]);
    const std::string& name = model.jointNames()[static_cast<std::size_t>(c)];
    limitDiff = std::max(limitDiff, std::abs(reportNumber(listed, name, rp, "trajectory.torque_limits_nm") - limits[c]));
  }
  if (listed.size() != finite)
    throw InputError(rp + ": trajectory.torque_limits_nm: " + std::to_string(listed.size()) + " joints, expected " +
                     std::to_string(finite) + " (the joints with an enforced torque limit)");
  agreement("report.json torque_limits_nm [N m]", limitDiff, 1e-12 * largest);

  // Pose goals (motion.optimized.goals.poses): the errors at their times from the motion.
  const std::vector<PoseGoal> goals = poseGoals(sc, model, root, motion.evaluate(motion.t0()));
  const nlohmann::json& reportedGoals = requireField(rt, "pose_goals", rp, "trajectory");
  if (!reportedGoals.is_array() || reportedGoals.size() != goals.size())
    throw InputError(rp + ": trajectory.pose_goals: expected a list of " + std::to_string(goals.size()) +
                     " goals (motion.optimized.goals.poses)");
  bool goalsPassed = true;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    PoseGoal g = goals[i];
    g.s = motion.t0() + g.s * T;  // the real-time motion's parameter
    const PoseGoalError e = poseGoalErrorAt(model, root, motion, g);
    const std::string path = "trajectory.pose_goals[" + std::to_string(i) + "]";
    const std::string name = "pose goal " + std::to_string(i) + " (" + g.link + ")";
    const auto row = [&](const std::string& what, const char* key, double recomputed, double limit) {
      CheckRow r{name + " " + what, reportNumber(reportedGoals[i], key, rp, path), recomputed, kNaN, limit, "ok", true};
      const bool same = std::abs(r.reported - recomputed) <= tol.length;
      const bool within = recomputed <= limit;
      goalsPassed = goalsPassed && within;
      if (!same || !within) {
        r.ok = false;
        r.verdict = !within ? format("violates the tolerance (%.6g vs %.6g)", recomputed, limit)
                            : "report.json disagrees with the recomputation";
      }
      add(r, !same);
    };
    row("position error [m]", "position_error_m", e.position, g.position_tolerance + tol.goal_relaxation);
    if (g.orientation) row("orientation error [rad]", "orientation_error_rad", e.orientation, g.orientation_tolerance + tol.goal_relaxation);
  }
  const nlohmann::json& rgoals = requireField(rdc, "pose_goals_passed", rp, "dense_check");
  if (!rgoals.is_boolean()) throw InputError(rp + ": dense_check.pose_goals_passed: expected true or false");
  add(CheckRow{"report.json dense_check.pose_goals_passed", rgoals.get<bool>() ? 1.0 : 0.0, goalsPassed ? 1.0 : 0.0, kNaN,
               kNaN, rgoals.get<bool>() == goalsPassed ? "ok" : "report.json disagrees with the recomputation",
               rgoals.get<bool>() == goalsPassed},
      true);

  const bool passed = violation <= tol.joint_limit && lim.velocity_ratio <= tol.ratio_limit &&
                      (!p.torque_limits || denseRatio <= tol.ratio_limit) &&
                      denseDrift <= p.contact_drift * (1.0 + tol.drift_relative) &&
                      comError <= p.com_tolerance + tol.com_relaxation;
  const nlohmann::json& rpassed = requireField(rdc, "trajectory_passed", rp, "dense_check");
  if (!rpassed.is_boolean()) throw InputError(rp + ": dense_check.trajectory_passed: expected true or false");
  const bool reported = rpassed.get<bool>();
  add(CheckRow{"report.json dense_check.trajectory_passed", reported ? 1.0 : 0.0, passed ? 1.0 : 0.0, kNaN, kNaN,
               reported == passed ? "ok" : "report.json disagrees with the recomputation", reported == passed},
      true);
}

}  // namespace contacto::io
