#pragma once
// Output folders: contacto writes only into a new folder, an empty one, or one it wrote itself
// earlier, and never deletes anything it did not write (README.md, "Output folders").
//
// Every output folder carries a marker file, `.contacto-output`, written first into the new folder;
// it lists the files contacto put there. A folder may be replaced only while it holds the marker
// and nothing but the files the marker lists. Everything else is refused with an InputError that
// says why and ends with "choose a new folder, or delete it yourself", before any work starts
// (validateOutputFolder) and again right before the new folder is swapped in.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace contacto {

/// Name of the marker file contacto writes into every output folder.
inline constexpr const char* kOutputMarkerName = ".contacto-output";

/// What an output folder is checked against, besides the fixed rules (file-system root, home
/// folder, current folder and their ancestors, symbolic links, files, unmarked folders).
struct OutputFolderRules {
  std::string option = "--out";                       ///< named in every message
  std::vector<std::filesystem::path> input_folders;   ///< folders of the run's inputs (refused)
};

/// What is at an output path that may be written.
enum class OutputFolderState {
  Missing,         ///< nothing there: the folder (and missing parents) will be created
  Empty,           ///< an empty folder: replaced by the new one
  PreviousOutput,  ///< a folder contacto wrote (marker, nothing else): replaced atomically
};

/// Checks that `dir` may receive an output folder; changes nothing on disk. InputError (exit 2)
/// naming `rules.option` and `dir`, with the reason and what to do, when it may not.
OutputFolderState validateOutputFolder(const std::filesystem::path& dir, const OutputFolderRules& rules = {});

/// Writes an output folder: a uniquely named new sibling (mkdtemp) receives the marker first, then
/// `fill(new_dir)` writes the files, then the marker is completed with their names. `dir` is then
/// validated again and the new folder takes its place: renamed in when `dir` is missing or empty,
/// exchanged atomically with a previous output (at every instant `dir` is the old or the new complete
/// folder), after which the old one is removed file by file (only the files its marker lists). On
/// any failure the new sibling is removed and `dir` is untouched.
void writeDirectoryAtomically(const std::filesystem::path& dir, const OutputFolderRules& rules,
                              const std::function<void(const std::filesystem::path& new_dir)>& fill);

/// Checks that `file` may be created as a new output file: not empty, not existing (contacto does
/// not overwrite a file it cannot prove it wrote), its folder existing and writable. InputError
/// naming `option` otherwise; changes nothing on disk.
void validateNewOutputFile(const std::filesystem::path& file, const std::string& option);

/// A path shortened for messages: paths longer than 160 characters keep their first and last
/// 60 characters and say how long they are.
std::string displayPath(const std::filesystem::path& p);

}  // namespace contacto
