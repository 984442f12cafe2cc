#pragma once
// The `--out` check every writing sub-command runs first, before any work (README.md, "Output
// folders"): the same rules writeDirectoryAtomically applies again when the folder is written.
#include <filesystem>
#include <string>
#include <vector>

#include "contacto/core/output_folder.hpp"

namespace contacto::cli {

/// Rules for `--out` of a run reading `inputs` (their folders may not be the output folder).
inline OutputFolderRules outputRules(const std::vector<std::string>& inputs) {
  OutputFolderRules rules;
  for (const std::string& f : inputs) rules.input_folders.push_back(std::filesystem::path(f).parent_path());
  return rules;
}

/// InputError (exit 2) unless `out` may receive this run's output folder; changes nothing on disk.
inline void validateOutOption(const std::string& out, const std::vector<std::string>& inputs) {
  validateOutputFolder(out, outputRules(inputs));
}

}  // namespace contacto::cli
