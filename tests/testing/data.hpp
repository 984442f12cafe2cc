#pragma once
// Paths to the shipped data (data/robots/...), for tests.
#include <cstdlib>
#include <string>

namespace contacto::testing {

/// Root of the project's data folder: $CONTACTO_DATA_DIR if set, else the source tree's data/.
inline std::string dataDir() {
  if (const char* env = std::getenv("CONTACTO_DATA_DIR")) return env;
  return CONTACTO_SOURCE_DATA_DIR;
}

inline std::string robotFile(const std::string& robot, const std::string& file) {
  return dataDir() + "/robots/" + robot + "/" + file;
}

}  // namespace contacto::testing
