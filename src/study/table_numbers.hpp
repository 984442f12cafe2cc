#pragma once
// Internal to the study layer: how its tables (Markdown, CSV, JSON) write numbers.
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "contacto/core/number_text.hpp"

namespace contacto::study::detail {

/// `v` printed with `fmt`; "-" for NaN (a value the row does not have).
inline std::string num(double v, const char* fmt = "%.4g") { return std::isnan(v) ? "-" : formatDouble(v, fmt); }

/// JSON has no non-finite numbers: null stands for them.
inline nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace contacto::study::detail
