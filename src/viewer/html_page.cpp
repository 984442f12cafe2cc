#include "contacto/viewer/html_page.hpp"

#include <cstddef>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string_view>

#include "contacto/core/atomic_file.hpp"
#include "contacto/core/error.hpp"
#include "contacto/core/output_folder.hpp"

// src/viewer/assets/, embedded by cmake/ContactoEmbed.cmake.
extern const char contacto_asset_viewer_html[];
extern const std::size_t contacto_asset_viewer_html_size;
extern const char contacto_asset_viewer_css[];
extern const std::size_t contacto_asset_viewer_css_size;
extern const char contacto_asset_viewer_js[];
extern const std::size_t contacto_asset_viewer_js_size;

namespace contacto::viewer {

namespace fs = std::filesystem;

namespace {

std::string htmlEscape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// Fills the template's {{SLOT}}s in one pass over the template, so text inserted into one slot is
/// never searched for another. Every slot must occur exactly once (else: a build bug).
std::string fillTemplate(std::string_view text, const std::map<std::string, std::string_view>& values) {
  std::string out;
  std::map<std::string, int> seen;
  std::size_t at = 0;
  while (true) {
    const auto open = text.find("{{", at);
    if (open == std::string_view::npos) break;
    const auto close = text.find("}}", open);
    if (close == std::string_view::npos) break;
    const std::string key(text.substr(open + 2, close - open - 2));
    const auto it = values.find(key);
    if (it == values.end()) throw std::logic_error("viewer template: unknown slot {{" + key + "}}");
    out.append(text.substr(at, open - at));
    out.append(it->second);
    ++seen[key];
    at = close + 2;
  }
  out.append(text.substr(at));
  for (const auto& [key, value] : values)
    if (seen[key] != 1) throw std::logic_error("viewer template: slot {{" + key + "}} must occur exactly once");
  return out;
}

}  // namespace

std::string viewerHtml(const nlohmann::json& view) {
  std::string data = view.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  // '<' only occurs inside JSON strings, where \u003c means the same: "</script>" cannot appear.
  std::string escaped;
  escaped.reserve(data.size());
  for (char c : data) {
    if (c == '<') escaped += "\\u003c";
    else escaped += c;
  }
  const std::string title = htmlEscape("contacto view: " + view.value("scenario", std::string("?")));
  return fillTemplate(std::string_view(contacto_asset_viewer_html, contacto_asset_viewer_html_size),
                      {{"GENERATOR", kViewerGenerator},
                       {"TITLE", title},
                       {"STYLE", std::string_view(contacto_asset_viewer_css, contacto_asset_viewer_css_size)},
                       {"DATA", escaped},
                       {"SCRIPT", std::string_view(contacto_asset_viewer_js, contacto_asset_viewer_js_size)}});
}

void writeViewerIntoOutputFolder(const fs::path& run_dir, const std::string& html, const std::string& file_name) {
  OutputFolderRules rules;
  rules.option = "the run folder";
  if (validateOutputFolder(run_dir, rules) != OutputFolderState::PreviousOutput)
    throw InputError(displayPath(run_dir) + ": not an output folder written by contacto (no " + kOutputMarkerName +
                     " marker); write the page elsewhere with --out FILE");
  writeDirectoryAtomically(run_dir, rules, [&](const fs::path& fresh) {
    for (const fs::directory_entry& e : fs::directory_iterator(run_dir)) {
      const std::string name = e.path().filename().string();
      // validateOutputFolder allowed only the marker and the files it lists: plain files.
      if (name == kOutputMarkerName || name == file_name) continue;
      fs::copy_file(e.path(), fresh / name);
    }
    writeFileAtomically(fresh / file_name,
                        [&](std::ostream& out) { out.write(html.data(), static_cast<std::streamsize>(html.size())); });
  });
}

void writeViewerAsNewFile(const fs::path& path, const std::string& html, const std::string& option) {
  validateNewOutputFile(path, option);
  writeNewFileAtomically(path, option,
                         [&](std::ostream& out) { out.write(html.data(), static_cast<std::streamsize>(html.size())); });
}

}  // namespace contacto::viewer
