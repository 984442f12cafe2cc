#pragma once
// Output files are written to a temporary sibling and renamed into place when complete, so a
// crash or an error never leaves a half-written file that looks complete.
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "contacto/core/error.hpp"

namespace contacto {

/// Calls `write(stream)` on `<path>.tmp-<pid>`, flushes, checks the stream, then renames to `path`.
/// On any failure (exception from `write`, I/O error) the temporary file is removed and the
/// exception propagates; `path` is then untouched.
void writeFileAtomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// Writes a whole output directory atomically: `fill(tmp_dir)` populates a temporary sibling
/// directory, which then replaces `dir` (an existing `dir` is removed only after `fill` succeeded).
void writeDirectoryAtomically(const std::filesystem::path& dir,
                              const std::function<void(const std::filesystem::path& tmp_dir)>& fill);

}  // namespace contacto
