#pragma once
// Output files are written to a uniquely named temporary sibling (mkstemp) and renamed into place
// when complete, so a crash or an error never leaves a half-written file that looks complete, and
// no file of the user's is ever taken for a temporary. Whole output folders: output_folder.hpp.
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "contacto/core/error.hpp"

namespace contacto {

/// Calls `write(stream)` on a new temporary file beside `path`, flushes, checks the stream, then
/// renames it to `path` (replacing it: for files inside a folder contacto owns). On any failure
/// (exception from `write`, I/O error) the temporary file is removed and the exception propagates;
/// `path` is then untouched.
void writeFileAtomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// Same, for a file that must not exist (validateNewOutputFile): the complete temporary is linked
/// to `path` only if nothing is there, so a file that appeared meanwhile is never overwritten
/// (InputError naming `option`).
void writeNewFileAtomically(const std::filesystem::path& path, const std::string& option,
                            const std::function<void(std::ostream&)>& write);

}  // namespace contacto
