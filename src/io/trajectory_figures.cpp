#include "contacto/io/trajectory_figures.hpp"

#include <cmath>

#include "contacto/core/atomic_file.hpp"
#include "contacto/io/check_trajectory.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/json_file.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/trajectory/spline_costs.hpp"
#include "contacto/trajectory/tracking.hpp"

namespace contacto::io {

const std::vector<std::string>& trajectoryFigureFiles() {
  static const std::vector<std::string> files{"torque_ratio.png", "com_drift.png"};
  return files;
}

CsvTable comTable(const TrajectoryRun& run, const std::vector<double>& times) {
  const TrajectorySetup& s = *run.setup;
  const double T = run.trajectory.duration;
  CsvTable com;
  com.columns = {"t", "com.x", "com.y", "com.z"};
  com.values.resize(static_cast<Eigen::Index>(times.size()), 4);
  Data<double> d(s.model);
  for (std::size_t i = 0; i < times.size(); ++i) {
    forwardKinematics(s.model, s.root, d, run.trajectory.q->evaluate(std::min(1.0, times[i] / T)));
    com.values(static_cast<Eigen::Index>(i), 0) = times[i];
    com.values.row(static_cast<Eigen::Index>(i)).tail<3>() = centerOfMass(s.model, d).transpose();
  }
  return com;
}

void addTrajectoryFigureReport(const TrajectoryRun& run, nlohmann::json& report) {
  const TrajectorySetup& s = *run.setup;
  const double T = run.trajectory.duration;
  nlohmann::json limits = nlohmann::json::object();
  if (s.settings.limits.torques)
    for (int c = 0; c < s.nq; ++c) {
      const double lim = s.settings.limits.torque_scale * s.model.effortLimits()[c];
      if (std::isfinite(lim) && lim > 0.0) limits[s.model.jointNames()[static_cast<std::size_t>(c)]] = lim;
    }
  report["trajectory"]["torque_limits_nm"] = limits;
  // The points of each non-root surface the drift rows hold (the others follow rigidly).
  nlohmann::json held = nlohmann::json::object();
  for (Eigen::Index i = 0; i < s.contact_set.surfaceCount(); ++i)
    if (i != s.contact_set.rootIndex()) held[s.contact_set.surface(i).name] = driftCheckPoints(s.contact_set.surface(i));
  report["trajectory"]["held_points"] = held;
  // Tracking (trajectory/tracking.hpp): each pose goal's error at the solution, the reference cost.
  const TrackingSettings& tracking = s.settings.tracking;
  nlohmann::json goals = nlohmann::json::array();
  bool goalsPassed = true;
  for (const PoseGoal& g : tracking.poses) {
    const PoseGoalError e = poseGoalErrorAt(s.model, s.root, *run.trajectory.q, g);
    const bool ok = e.position <= g.position_tolerance + TrajectoryCheckTolerances{}.goal_relaxation &&
                    (!g.orientation || e.orientation <= g.orientation_tolerance + TrajectoryCheckTolerances{}.goal_relaxation);
    goalsPassed = goalsPassed && ok;
    nlohmann::json j = {{"link", g.link},
                        {"point", {g.point.x(), g.point.y(), g.point.z()}},
                        {"time_s", g.s * T},
                        {"target_position", {g.position.x(), g.position.y(), g.position.z()}},
                        {"position_error_m", e.position},
                        {"position_tolerance_m", g.position_tolerance},
                        {"passed", ok}};
    if (g.orientation) {
      j["target_orientation_wxyz"] = {g.orientation->w(), g.orientation->x(), g.orientation->y(), g.orientation->z()};
      j["orientation_error_rad"] = e.orientation;
      j["orientation_tolerance_rad"] = g.orientation_tolerance;
    }
    goals.push_back(j);
  }
  report["trajectory"]["pose_goals"] = goals;
  if (tracking.weight_reference > 0.0)
    report["trajectory"]["reference_cost"] = tracking.weight_reference *
        SplineQuadraticCost::reference(*run.trajectory.q, trackingReference(s), Eigen::VectorXd::Ones(s.nq))
            .value(run.trajectory.q->controlPoints(), T);
  nlohmann::json& dc = report["dense_check"];
  dc["pose_goals_passed"] = goalsPassed;
  dc["passed"] = dc.value("passed", false) && goalsPassed;
}

FigureResult drawTrajectoryFigures(const std::filesystem::path& plot_script, const std::filesystem::path& tmp, bool draw,
                                   nlohmann::json& report) {
  FigureResult r;
  if (draw) {
    // The script needs report.json's trajectory entries: write the report as it is now.
    writeJson(tmp / "report.json", report);
    r = makeFigures(plot_script, tmp, {}, trajectoryFigureFiles());
    nlohmann::json& f = report["figures"];
    const bool before = f.contains("made") && f["made"].is_boolean() && f["made"].get<bool>();
    for (const std::string& file : r.files) f["files"].push_back(file);
    f["made"] = before && r.made;
    if (!r.made) f["note"] = f.value("note", std::string()).empty() ? r.note : f["note"].get<std::string>() + "; " + r.note;
  } else {
    r.note = "figures disabled (output.figures: false)";
  }
  return r;
}

}  // namespace contacto::io
