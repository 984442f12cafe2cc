#pragma once
// Numbers in text (messages, tables, CSV files), written one way: a printf conversion of a double.
// "%.17g" round-trips a double (CSV files); "%g" is how a number reads in a message, as typed.
#include <cstdio>
#include <string>

namespace contacto {

/// `v` as printf writes it with `format` (one double conversion, e.g. "%.17g", "%.4f").
inline std::string formatDouble(double v, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace contacto
