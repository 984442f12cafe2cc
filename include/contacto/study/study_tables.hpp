#pragma once
/// \file
/// Tables of the frontier and scaling studies (Markdown, CSV, JSON), written atomically.
#include <filesystem>
#include <string>
#include <vector>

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
/// frontier_<parameter>.md / .csv / .json in dir (created if needed), atomically.
void writeFrontier(const std::vector<FrontierRow>& rows, FrontierParameter parameter, const std::filesystem::path& dir);

std::string scalingMarkdown(const std::vector<ScalingPoint>& points);
std::string scalingCsv(const std::vector<ScalingPoint>& points);
std::string scalingJson(const std::vector<ScalingPoint>& points);
/// scaling.md / .csv / .json in dir (created if needed), atomically. The Markdown and JSON carry,
/// per formulation, the least-squares slope of solve time against intervals (for the problem with
/// the most interval counts) and against contact points.
void writeScaling(const std::vector<ScalingPoint>& points, const std::filesystem::path& dir);

}  // namespace contacto::study
