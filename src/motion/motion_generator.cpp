#include "contacto/motion/motion_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "contacto/core/error.hpp"
#include "contacto/core/finite.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/motion/min_jerk.hpp"
#include "contacto/motion/whole_body_ik.hpp"

namespace contacto {

const char* toString(MotionKind kind) {
  switch (kind) {
    case MotionKind::LowerCom: return "lower_com";
    case MotionKind::SingleSupportLowerCom: return "single_support_lower_com";
    case MotionKind::SwayCom: return "sway_com";
  }
  return "unknown";
}

MotionKind motionKindFromString(const std::string& name) {
  for (MotionKind k : {MotionKind::LowerCom, MotionKind::SingleSupportLowerCom, MotionKind::SwayCom})
    if (name == toString(k)) return k;
  throw InputError("motion kind '" + name + "': expected one of lower_com, single_support_lower_com, sway_com");
}

namespace {

void validate(const Model& model, const MotionSpec& s) {
  const std::string where = "motion spec '" + s.name + "': ";
  if (!(s.duration > 0.0) || !std::isfinite(s.duration)) throw InputError(where + "duration must be > 0");
  if (!std::isfinite(s.com_offset)) throw InputError(where + "com_offset must be finite");
  if (s.reference_posture.size() != model.nq())
    throw InputError(where + "reference_posture has " + std::to_string(s.reference_posture.size()) +
                     " entries, the model has nq = " + std::to_string(model.nq()));
  requireFinite(s.reference_posture, where + "reference_posture");
  if (!model.hasLink(s.root_link)) throw InputError(where + "root_link '" + s.root_link + "' is not a link of the model");
  for (const auto& l : s.held_links)
    if (!model.hasLink(l)) throw InputError(where + "held link '" + l + "' is not a link of the model");
  if (!s.wrist_link.empty() && !model.hasLink(s.wrist_link))
    throw InputError(where + "wrist_link '" + s.wrist_link + "' is not a link of the model");
  if (s.kind == MotionKind::SingleSupportLowerCom && (s.lifted_link.empty() || !model.hasLink(s.lifted_link)))
    throw InputError(where + "single support needs lifted_link (the free foot), got '" + s.lifted_link + "'");
  if (s.degree < 1 || s.control_points < s.degree + 1)
    throw InputError(where + "need degree >= 1 and control_points >= degree + 1");
  if (!(s.keyframe_step > 0.0) || s.keyframe_step > s.duration)
    throw InputError(where + "keyframe_step must be in (0, duration]");
  for (const auto& [joint, factor] : s.joint_posture_weights) {
    if (!model.hasJoint(joint)) throw InputError(where + "posture weight for unknown joint '" + joint + "'");
    if (!(factor > 0.0) || !std::isfinite(factor))
      throw InputError(where + "posture weight of '" + joint + "' must be > 0");
  }
  if (!(s.joint_limit_margin >= 0.0)) throw InputError(where + "joint_limit_margin must be >= 0");
  if (!(s.check_rate > 0.0)) throw InputError(where + "check_rate must be > 0");
  if (s.kind == MotionKind::SwayCom && (!(s.sway_frequency > 0.0) || !(s.sway_ramp > 0.0) || s.sway_ramp > 0.5 * s.duration))
    throw InputError(where + "sway needs sway_frequency > 0 and 0 < sway_ramp <= duration / 2");
}

std::string describe(const IkResult& r) {
  std::ostringstream os;
  os << toString(r.status) << " after " << r.iterations << " iterations;";
  for (const auto& t : r.tasks)
    os << " " << t.label << ": " << t.position_error << " m, " << t.orientation_error << " rad;";
  return os.str();
}

Eigen::Isometry3d poseOf(const Model& model, const Data<double>& data, const std::string& link) {
  return toIsometry(framePose(model, data, model.linkIndex(link)));
}

}  // namespace

MotionCheck checkMotion(const Model& model, const JointMotion& motion,
                        const std::vector<std::pair<std::string, Eigen::Isometry3d>>& held,
                        const std::vector<std::string>& orientation_only, const ComProfile& com, double rate) {
  if (!(rate > 0.0)) throw InputError("checkMotion: rate must be > 0");
  const FixedRoot root = motion.fixedRoot(model);
  Data<double> data(model);
  MotionCheck check;
  std::vector<std::size_t> links;
  for (const auto& [name, pose] : held) {
    HeldBodyDrift d;
    d.link = name;
    d.orientation_only = std::find(orientation_only.begin(), orientation_only.end(), name) != orientation_only.end();
    check.held.push_back(d);
    links.push_back(model.linkIndex(name));
  }
  const double T = motion.duration();
  const int n = std::max(1, static_cast<int>(std::ceil(T * rate)));
  const Eigen::VectorXd& lo = model.lowerLimits();
  const Eigen::VectorXd& hi = model.upperLimits();
  Eigen::VectorXd q(model.nq());
  for (int i = 0; i <= n; ++i) {
    const double t = std::min(T, T * i / n);
    motion.trajectory.evaluate(t, 0, q);
    forwardKinematics(model, root, data, q);
    for (std::size_t h = 0; h < held.size(); ++h) {
      const Pose<double> P = framePose(model, data, links[h]);
      const Eigen::Isometry3d& target = held[h].second;
      if (!check.held[h].orientation_only)
        check.held[h].position = std::max(check.held[h].position, (P.translation - target.translation()).norm());
      check.held[h].orientation = std::max(
          check.held[h].orientation, rotationLog(P.rotation * target.linear().transpose()).norm());
    }
    if (com.at) {
      const Eigen::Vector3d e = centerOfMass(model, data) - com.at(t)[0];
      double s = 0;
      for (int k = 0; k < 3; ++k)
        if (com.axes[k]) s += e[k] * e[k];
      check.max_com_error = std::max(check.max_com_error, std::sqrt(s));
    }
    for (int j = 0; j < model.nq(); ++j)
      check.max_joint_limit_violation =
          std::max({check.max_joint_limit_violation, lo[j] - q[j], q[j] - hi[j]});
    ++check.samples;
  }
  for (const auto& d : check.held) {
    check.max_position_drift = std::max(check.max_position_drift, d.position);
    check.max_orientation_drift = std::max(check.max_orientation_drift, d.orientation);
  }
  return check;
}

GeneratedMotion generateMotion(const Model& model, const MotionSpec& spec, const IkSettings& settings) {
  validate(model, spec);
  const Eigen::VectorXd& q_ref = spec.reference_posture;
  const Eigen::Isometry3d root_pose = linkPoseFromUrdfRoot(model, spec.root_link, q_ref, spec.base_pose);
  const FixedRoot root(model, spec.root_link, root_pose);
  WholeBodyIk ik(model, root);
  ik.setJointLimitMargin(spec.joint_limit_margin);
  Data<double> data(model);
  forwardKinematics(model, root, data, q_ref);

  // Held links at their pose in the reference posture (the lifted foot is raised first).
  std::vector<std::pair<std::string, Eigen::Isometry3d>> held;
  for (const auto& l : spec.held_links) held.emplace_back(l, poseOf(model, data, l));
  Eigen::VectorXd q_start = q_ref;
  int iterations = 0;
  IkTask posture = IkTask::posture(q_ref, spec.posture_weight);
  if (!spec.joint_posture_weights.empty()) {
    posture.posture_weights = Eigen::VectorXd::Ones(model.nq());
    for (const auto& [joint, factor] : spec.joint_posture_weights) posture.posture_weights[model.jointIndex(joint)] = factor;
  }

  if (spec.kind == MotionKind::SingleSupportLowerCom) {
    Eigen::Isometry3d lifted = poseOf(model, data, spec.lifted_link);
    lifted.translation().z() += spec.foot_lift;
    held.emplace_back(spec.lifted_link, lifted);
    Eigen::Vector3d c = centerOfMass(model, data);
    const Eigen::Vector3d over = root_pose * spec.support_point;
    c.x() = over.x();
    c.y() = over.y();
    std::vector<IkTask> tasks{IkTask::centerOfMass(c), posture};
    for (const auto& [name, pose] : held) tasks.push_back(IkTask::pose(model, name, pose.linear(), pose.translation()));
    const IkResult r = ik.solve(tasks, q_ref, settings);
    if (!r.converged())
      throw NumericError("motion '" + spec.name + "': no single-support posture (CoM over " + spec.root_link +
                         ", " + spec.lifted_link + " lifted): " + describe(r));
    q_start = r.q;
    iterations += r.iterations;
    forwardKinematics(model, root, data, q_start);
  }
  std::vector<std::string> orientation_only;
  if (!spec.wrist_link.empty()) {
    held.emplace_back(spec.wrist_link, poseOf(model, data, spec.wrist_link));
    orientation_only.push_back(spec.wrist_link);
  }

  // CoM profile (eq.-free: a minimum-jerk height change, or a windowed sine sideways).
  ComProfile com;
  com.initial = centerOfMass(model, data);
  const Eigen::Vector3d c0 = com.initial;
  const double T = spec.duration, offset = spec.com_offset;
  if (spec.kind == MotionKind::SwayCom) {
    const double w = 2.0 * std::numbers::pi * spec.sway_frequency, ramp = spec.sway_ramp;
    com.at = [=](double t) {
      const auto win = minimumJerkWindow(t, T, ramp);
      const double s = std::sin(w * t), c = std::cos(w * t);
      // y = A win sin(wt): product rule up to the second derivative.
      const double y = offset * win[0] * s;
      const double yd = offset * (win[1] * s + win[0] * w * c);
      const double ydd = offset * (win[2] * s + 2.0 * win[1] * w * c - win[0] * w * w * s);
      return std::array<Eigen::Vector3d, 3>{c0 + Eigen::Vector3d(0, y, 0), Eigen::Vector3d(0, yd, 0),
                                            Eigen::Vector3d(0, ydd, 0)};
    };
  } else {
    com.at = [=](double t) {
      const auto s = minimumJerkTransition(t, 0.0, T, 0.0, offset);
      return std::array<Eigen::Vector3d, 3>{c0 + Eigen::Vector3d(0, 0, s[0]), Eigen::Vector3d(0, 0, s[1]),
                                            Eigen::Vector3d(0, 0, s[2])};
    };
  }

  // Keyframes, each warm-started from the previous solution.
  std::vector<IkTask> tasks{IkTask::centerOfMass(c0), posture};
  for (const auto& [name, pose] : held) {
    if (name == spec.wrist_link)
      tasks.push_back(IkTask::orientation(model, name, pose.linear()));
    else
      tasks.push_back(IkTask::pose(model, name, pose.linear(), pose.translation()));
  }
  const int K = std::max(2, static_cast<int>(std::lround(T / spec.keyframe_step)) + 1);
  std::vector<double> times;
  Eigen::MatrixXd keyframes(model.nq(), K);
  double max_keyframe_error = 0.0;
  Eigen::VectorXd q = q_start;
  for (int k = 0; k < K; ++k) {
    const double t = T * k / (K - 1);
    tasks[0].target_position = com.at(t)[0];
    const IkResult r = ik.solve(tasks, q, settings);
    if (!r.converged()) {
      std::ostringstream os;
      os << "motion '" << spec.name << "': keyframe IK failed at t = " << t << " s: " << describe(r);
      throw NumericError(os.str());
    }
    q = r.q;
    times.push_back(t);
    keyframes.col(k) = q;
    iterations += r.iterations;
    max_keyframe_error = std::max({max_keyframe_error, r.max_position_error, r.max_orientation_error});
  }

  JointSplineOptions fit;
  fit.degree = spec.degree;
  fit.control_points = spec.control_points;
  GeneratedMotion out{spec,
                      JointMotion{model.jointNames(), fitJointSpline(times, keyframes, fit), spec.root_link, root_pose},
                      com,
                      times,
                      keyframes,
                      iterations,
                      max_keyframe_error,
                      held,
                      {}};
  out.check = checkMotion(model, out.motion, held, orientation_only, com, spec.check_rate);
  return out;
}

}  // namespace contacto
