#include "contacto/io/scenario_tracking.hpp"

#include <cmath>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"

namespace contacto::io {

namespace {

std::string fieldOf(std::size_t i, const std::string& key) {
  return "motion.optimized.goals.poses[" + std::to_string(i) + "]" + (key.empty() ? "" : "." + key);
}

[[noreturn]] void fail(const Scenario& s, const std::string& field, const std::string& message) {
  throw InputError(s.path.string() + ": " + field + ": " + message);
}

}  // namespace

std::vector<PoseGoalParams> readPoseGoals(const YamlField& poses, double duration) {
  std::vector<PoseGoalParams> out;
  for (const YamlField& item : poses.items(1)) {
    item.requireMap({"link", "point", "time", "position", "offset", "orientation", "position_tolerance",
                     "orientation_tolerance"});
    PoseGoalParams g;
    g.link = item.required("link").string();
    if (item.child("point").present()) g.point = Eigen::Vector3d(item.child("point").vector(3));
    g.time = item.required("time").numberIn(0.0, duration);
    const YamlField position = item.child("position"), offset = item.child("offset");
    if (position.present() == offset.present()) item.fail("give exactly one of position (world, m) or offset (m, from the start)");
    if (position.present()) g.position = Eigen::Vector3d(position.vector(3));
    if (offset.present()) g.offset = Eigen::Vector3d(offset.vector(3));
    if (const YamlField o = item.child("orientation"); o.present()) {
      const Eigen::Vector4d wxyz = o.vector(4);
      if (std::abs(wxyz.norm() - 1.0) > 1e-6) o.expected("a unit quaternion [w, x, y, z]");
      g.orientation = Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized();
    }
    g.position_tolerance = item.child("position_tolerance").positive(g.position_tolerance);
    g.orientation_tolerance = item.child("orientation_tolerance").positive(g.orientation_tolerance);
    if (!(g.orientation_tolerance < M_PI)) item.child("orientation_tolerance").expected("a tolerance < pi rad");
    out.push_back(std::move(g));
  }
  return out;
}

void checkReferenceWeight(const YamlField& optimized, const OptimizedMotionParams& p) {
  if (p.weight_reference > 0.0 && p.reference == "none")
    optimized.child("weights").child("reference").fail(
        "a reference cost needs motion.optimized.reference (posture, or {generated: ...} / {csv: ...})");
  if (p.reference != "none" && !(p.weight_reference > 0.0))
    optimized.child("reference").fail("a reference needs motion.optimized.weights.reference > 0");
}

TrackingSettings trackingSettings(const Scenario& s, const Model& model, const FixedRoot& root, const Eigen::VectorXd& q0) {
  const OptimizedMotionParams& p = s.motion.optimized;
  TrackingSettings t;
  t.weight_reference = p.weight_reference;
  if (p.reference == "motion") {
    Scenario given = s;
    given.motion = *p.reference_motion;
    ScenarioProblem ref = [&] {
      try {
        return buildScenarioProblem(given);
      } catch (const InputError& e) {
        throw InputError(s.path.string() + ": motion.optimized.reference: " + e.what());
      }
    }();
    const BSpline& m = ref.input.motion;
    const double T = m.t1() - m.t0();
    if (std::abs(T - p.duration) > 1e-9 * p.duration)
      fail(s, "motion.optimized.reference", "the reference lasts " + std::to_string(T) + " s, the optimized motion " +
                                                std::to_string(p.duration) + " s (motion.optimized.duration)");
    if (ref.input.root_link != model.linkName(root.rootLink()) ||
        !ref.input.root_pose.isApprox(root.rootLinkPose(), 1e-9))
      fail(s, "motion.optimized.reference", "the reference's fixed root (link " + ref.input.root_link +
                                                ") is not where the optimized motion's root is");
    std::vector<double> knots = m.knots();
    for (double& u : knots) u = u == m.t1() ? 1.0 : (u - m.t0()) / T;  // the clamped end exactly 1
    t.reference = BSpline(m.degree(), std::move(knots), m.controlPoints());
  }
  t.poses = poseGoals(s, model, root, q0);
  return t;
}

std::vector<PoseGoal> poseGoals(const Scenario& s, const Model& model, const FixedRoot& root, const Eigen::VectorXd& q0) {
  const OptimizedMotionParams& p = s.motion.optimized;
  std::vector<PoseGoal> out;
  Data<double> d(model);
  forwardKinematics(model, root, d, q0);
  for (std::size_t i = 0; i < p.pose_goals.size(); ++i) {
    const PoseGoalParams& g = p.pose_goals[i];
    if (!model.hasLink(g.link)) fail(s, fieldOf(i, "link"), "no link '" + g.link + "' in " + s.robot.urdf.string());
    PoseGoal goal;
    goal.link = g.link;
    goal.point = g.point;
    goal.s = std::min(1.0, g.time / p.duration);
    goal.position = g.position ? *g.position
                               : Eigen::Vector3d(pointPosition(model, d, model.linkPoint(g.link, g.point)) + *g.offset);
    goal.orientation = g.orientation;
    goal.position_tolerance = g.position_tolerance;
    goal.orientation_tolerance = g.orientation_tolerance;
    out.push_back(std::move(goal));
  }
  return out;
}

}  // namespace contacto::io
