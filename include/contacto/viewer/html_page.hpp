#pragma once
// The self-contained viewer page: one HTML file holding its style, its script (written in this
// project: src/viewer/assets/, embedded at build time) and the view's JSON. It opens with no
// network and no server (file://).
//
// Output rules (docs/viewer.md, README "Output folders"): the page goes either into the run's own
// output folder, which is then rewritten as a whole by core's writeDirectoryAtomically (its files
// copied, view.html added, the marker listing it), or into a new file that must not exist. Nothing
// that contacto did not write is ever replaced.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace contacto::viewer {

/// In the <head> of every page: says what wrote it (not a permission to overwrite it).
inline constexpr const char* kViewerGenerator = "<meta name=\"generator\" content=\"contacto view\">";

/// The page for a view (viewJson). The JSON is embedded with '<' escaped, so no string in it can
/// close the <script> element; the title is HTML-escaped.
std::string viewerHtml(const nlohmann::json& view);

/// Adds (or replaces) `file_name` in the output folder `run_dir` that contacto wrote: the folder is
/// validated (validateOutputFolder must find a previous output), then replaced atomically by a copy
/// of its files plus the page. InputError (exit 2) if `run_dir` is not a folder contacto wrote.
void writeViewerIntoOutputFolder(const std::filesystem::path& run_dir, const std::string& html,
                                 const std::string& file_name = "view.html");

/// Writes the page to `path`, which must not exist (validateNewOutputFile; `option` names it in
/// messages): never overwrites anything.
void writeViewerAsNewFile(const std::filesystem::path& path, const std::string& html, const std::string& option = "--out");

}  // namespace contacto::viewer
