#pragma once
// `contacto check DIR`: recomputes a solve output from its own files. The evaluator is rebuilt
// from solution.json (motion and f~ splines, root pose) and the scenario it embeds; then
//  - forces.csv and trajectory.csv must equal the recomputed values at their times;
//  - the Newton–Euler residual and the cone margins are recomputed from forces.csv itself
//    (d_f from the exact motion, positions / forces / normals from the file, mu from report.json);
//  - the dense check (output times + interval critical points) is recomputed and compared with
//    report.json's dense_check;
//  - the result is valid when the status is solved and the dense check passes its limits.
#include <filesystem>
#include <string>
#include <vector>

namespace contacto::io {

/// One line of the table printed by `contacto check`.
struct CheckRow {
  std::string quantity;
  double reported = 0.0;    ///< report.json (NaN if not applicable)
  double recomputed = 0.0;  ///< from solution.json + scenario (exact functions)
  double from_csv = 0.0;    ///< from the CSV files (NaN if not applicable)
  double limit = 0.0;       ///< the bound the value must respect (NaN if none)
  std::string verdict;      ///< "ok" or what is wrong
  bool ok = true;
};

struct OutputCheck {
  std::vector<CheckRow> rows;
  std::string status;            ///< report.json status
  bool agrees = true;            ///< files consistent with the recomputation
  bool valid = true;             ///< solved and within the dense-check limits
  std::vector<std::string> problems;  ///< human-readable list of what failed
  int csv_samples = 0;
  int dense_samples = 0;
};

/// Runs the check. InputError for missing or malformed files (a file, column or field named).
OutputCheck checkOutputDirectory(const std::filesystem::path& dir);

/// The table as text (fixed-width columns).
std::string formatCheckTable(const OutputCheck& check);

}  // namespace contacto::io
