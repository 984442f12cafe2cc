#pragma once
// Figures of a solve output directory (paper Figs. 4-7), drawn by scripts/plot_forces.py with
// Debian's /usr/bin/python3 and its matplotlib (not whatever python3 comes first on PATH, which
// may lack matplotlib). A missing interpreter or matplotlib is reported, never fatal.
#include <filesystem>
#include <string>
#include <vector>

namespace contacto::io {

/// Outcome of drawing the figures.
struct FigureResult {
  bool made = false;               ///< every figure was written
  std::string note;                ///< why not (or "" when made)
  std::vector<std::string> files;  ///< file names written in the directory (cone_ratio.png, ...)
};

/// The interpreter used for figures: $CONTACTO_PYTHON if set, else /usr/bin/python3.
std::filesystem::path figurePython();

/// Runs `python script dir` (stdout/stderr of the script go to `log`, a file path, or are
/// discarded when log is empty). Never throws for a missing interpreter, matplotlib or script.
/// `expected`: the figure files the script must write (default: the solve's two figures).
FigureResult makeFigures(const std::filesystem::path& script, const std::filesystem::path& dir,
                         const std::filesystem::path& log = {},
                         const std::vector<std::string>& expected = {"cone_ratio.png", "contact_forces.png"});

}  // namespace contacto::io
