#pragma once
/// \file
/// What an optimized motion's output adds for its figures (issue 12): com.csv (t, com.x, com.y,
/// com.z: the whole-body centre of mass of the optimized motion at the output times),
/// report.json's trajectory.torque_limits_nm (the enforced limit of every joint with one: scale *
/// URDF effort), and the figures of scripts/plot_trajectory.py: torque_ratio.png (|tau| / limit
/// per joint over time) and com_drift.png (CoM, drift of the non-root surfaces against the bound).
/// `contacto check` recomputes com.csv and the limits (io/check_trajectory.hpp).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "contacto/io/csv.hpp"
#include "contacto/io/figures.hpp"
#include "contacto/io/trajectory_run.hpp"

namespace contacto::io {

/// The figure files plot_trajectory.py writes.
const std::vector<std::string>& trajectoryFigureFiles();

/// com.csv's table at `times`: t, com.x, com.y, com.z (world, forward kinematics of the optimized motion).
CsvTable comTable(const TrajectoryRun& run, const std::vector<double>& times);

/// report.json's trajectory.torque_limits_nm, held_points, pose_goals (each goal's error at the
/// solution), reference_cost, and dense_check.pose_goals_passed (into its "passed").
void addTrajectoryFigureReport(const TrajectoryRun& run, nlohmann::json& report);

/// When `draw`, runs `plot_script` on the output folder `tmp` (which must hold torques.csv and
/// com.csv; report.json is written first, as it is now, for the script) and adds the outcome to
/// report.json's "figures" (files appended, made only if the force figures were made too).
FigureResult drawTrajectoryFigures(const std::filesystem::path& plot_script, const std::filesystem::path& tmp, bool draw,
                                   nlohmann::json& report);

}  // namespace contacto::io
