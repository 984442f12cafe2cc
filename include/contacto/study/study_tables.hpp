#pragma once
/// \file
/// Tables of the frontier and scaling studies (Markdown, CSV, JSON), written atomically.
#include <filesystem>
#include <string>
#include <vector>

#include "contacto/core/output_folder.hpp"
#include "contacto/study/frontier.hpp"
#include "contacto/study/scaling.hpp"

namespace contacto::study {

/// One row per (problem, formulation) frontier.
struct FrontierRow {
  std::string problem;
  FrontierResult result;
};

std::string frontierMarkdown(const std::vector<FrontierRow>& rows);
std::string frontierCsv(const std::vector<FrontierRow>& rows);
std::string frontierJson(const std::vector<FrontierRow>& rows);
/// Every bisection solve: problem, formulation, parameter, step, value, status, iterations, time.
std::string frontierStepsCsv(const std::vector<FrontierRow>& rows);
/// The output folder dir with frontier_<parameter>.md / .csv / .json and frontier_<parameter>_steps.csv
/// (writeDirectoryAtomically: dir must be new, empty or a previous contacto output).
void writeFrontier(const std::vector<FrontierRow>& rows, FrontierParameter parameter, const std::filesystem::path& dir,
                   const OutputFolderRules& rules = {});

std::string scalingMarkdown(const std::vector<ScalingPoint>& points);
std::string scalingCsv(const std::vector<ScalingPoint>& points);
std::string scalingJson(const std::vector<ScalingPoint>& points);
/// The output folder dir with scaling.md / .csv / .json (writeDirectoryAtomically). The Markdown and JSON carry,
/// per formulation and for solved runs, fits of solve time against intervals (for the problem with
/// the most interval counts) and against contact points (at the interval count measured on the
/// most problems): the power-law exponent (log-log slope; 1 = linear growth), the exponent of the
/// time per iteration, and a straight line.
void writeScaling(const std::vector<ScalingPoint>& points, const std::filesystem::path& dir,
                  const OutputFolderRules& rules = {});

}  // namespace contacto::study
