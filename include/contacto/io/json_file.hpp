#pragma once
// JSON files (report.json, solution.json) with nlohmann::json: reading with InputError naming the
// file, writing with full double precision (nlohmann prints the shortest round-tripping form).
#include <filesystem>
#include <string>

#include <Eigen/Core>

#include <nlohmann/json.hpp>

namespace contacto::io {

/// Parses a JSON file. InputError "<file>: cannot open" / "<file>: malformed JSON: ...".
nlohmann::json readJson(const std::filesystem::path& path);

/// Writes `value` (indented by 2) to `path` atomically (writeFileAtomically).
/// NumericError if it holds a non-finite number (JSON has none; nlohmann would write null).
void writeJson(const std::filesystem::path& path, const nlohmann::json& value);

/// Field access with messages naming the file and the JSON path ("dense_check.min_cone_margin").
const nlohmann::json& requireField(const nlohmann::json& object, const std::string& key, const std::string& file,
                                   const std::string& path = "");
double requireNumber(const nlohmann::json& object, const std::string& key, const std::string& file,
                     const std::string& path = "");
/// The same for a string, true / false and a list ("<file>: <path>: expected a string" ...).
std::string requireString(const nlohmann::json& object, const std::string& key, const std::string& file,
                          const std::string& path = "");
bool requireBool(const nlohmann::json& object, const std::string& key, const std::string& file,
                 const std::string& path = "");
const nlohmann::json& requireArray(const nlohmann::json& object, const std::string& key, const std::string& file,
                                   const std::string& path = "");
/// A list of 3 numbers; InputError "<what>: expected a list of 3 numbers" otherwise.
Eigen::Vector3d vector3FromJson(const nlohmann::json& value, const std::string& what);

}  // namespace contacto::io
