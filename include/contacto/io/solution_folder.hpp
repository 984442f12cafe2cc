#pragma once
/// \file
/// A `contacto solve` output folder read back into one struct: the parsed files (report.json,
/// solution.json, forces.csv, trajectory.csv, surface_forces.csv, torques.csv when present) and the
/// problem rebuilt from solution.json and the scenario it embeds (overrides applied, motion and f~
/// splines, root pose, intervals). Shared by `contacto check` (check_outputs.hpp), `contacto
/// certify` (certify_outputs.hpp) and the trajectory checks, so that every reader validates the
/// files the same way and names the same file and field when one is malformed.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "contacto/forces/force_optimization.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/spline/bspline.hpp"

namespace contacto::io {

struct SolutionFolder {
  std::filesystem::path dir;
  std::string report_file, solution_file;  ///< DIR/report.json, DIR/solution.json (for messages)
  nlohmann::json report, solution;         ///< objects; solution.json's format and keys validated
  CsvTable forces, trajectory, surface_forces;
  std::optional<CsvTable> torques;  ///< torques.csv: written for motion.optimized scenarios only
  std::string status;               ///< report.json status (not parsed: the reader decides)

  /// Rebuilt from solution.json: the embedded scenario with its overrides, the force problem of
  /// its motion (motion_spline, real time; root link and pose), f~ (real time), the intervals.
  Scenario scenario;
  ForceOptimizationInput input;
  BSpline force_spline;
  std::vector<std::pair<double, double>> intervals;
};

/// Reads and validates DIR. InputError naming the file and the field (or column) for a missing,
/// malformed or inconsistent file, including numerical preconditions the files' numbers break
/// (knots out of order, non-finite control points).
SolutionFolder loadSolutionFolder(const std::filesystem::path& dir);

}  // namespace contacto::io
