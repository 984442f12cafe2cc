#pragma once
// Paths used by the io tests: the shipped examples/ and scripts/ folders (siblings of data/).
#include <filesystem>
#include <string>

#include "testing/data.hpp"
#include "testing/temp_dir.hpp"

namespace contacto::testing {

inline std::filesystem::path sourceRoot() { return std::filesystem::path(dataDir()).parent_path(); }
inline std::filesystem::path examplesDir() { return sourceRoot() / "examples"; }
inline std::filesystem::path scriptsDir() { return sourceRoot() / "scripts"; }

}  // namespace contacto::testing
