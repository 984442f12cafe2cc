#pragma once
// Shared by the libFuzzer harnesses (fuzz/CMakeLists.txt): bad input may only end in an InputError
// (the CLI's exit 2). Any other exception escapes the harness and libFuzzer reports it as a crash,
// like a signal, a sanitizer report, a leak or a time-out.
#include <cstddef>
#include <cstdint>
#include <string>

#include "contacto/core/error.hpp"

namespace contacto::fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `f`; swallows InputError only.
template <class F>
void expectOnlyInputErrors(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  }
}

inline std::string dataDir() { return CONTACTO_SOURCE_DATA_DIR; }

}  // namespace contacto::fuzz
