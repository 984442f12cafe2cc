#pragma once
/// \file
/// What an optimized motion's output adds for its figures (issue 12): com.csv (t, com.x, com.y,
/// com.z: the whole-body centre of mass of the optimized motion at the output times),
/// report.json's trajectory.torque_limits_nm (the enforced limit of every joint with one: scale *
/// URDF effort), and the figures of scripts/plot_trajectory.py: torque_ratio.png (|tau| / limit
/// per joint over time) and com_drift.png (CoM, drift of the non-root surfaces against the bound).
/// `contacto check` recomputes com.csv and the limits (io/check_trajectory.hpp).
#include <filesystem>
#include <memory>
#include <vector>

#include "contacto/io/figures.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "contacto/io/trajectory_run.hpp"

namespace contacto::io {

/// The figure files plot_trajectory.py writes.
const std::vector<std::string>& trajectoryFigureFiles();

/// Writes com.csv and the limits, then (when `draw`) runs `plot_script` on the output folder after
/// torques.csv is there: call it after trajectoryOutputs. The figures' outcome is added to
/// report.json's "figures" (files appended, made only if both runs made theirs) and kept in
/// `*figures` for the caller's summary. `run` must outlive the returned function.
ExtraOutputs trajectoryFigureOutputs(const TrajectoryRun& run, const std::vector<double>& times,
                                     const std::filesystem::path& plot_script, bool draw,
                                     std::shared_ptr<FigureResult> figures);

}  // namespace contacto::io
