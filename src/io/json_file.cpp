#include "contacto/io/json_file.hpp"

#include <cmath>
#include <fstream>

#include "contacto/core/atomic_file.hpp"
#include "contacto/core/error.hpp"
#include "contacto/core/input_file.hpp"

namespace contacto::io {

namespace {
constexpr int kMaxJsonNesting = 256;
}  // namespace

nlohmann::json readJson(const std::filesystem::path& path) {
  const std::string text = readInputFile(path.string(), "JSON file", kMaxJsonBytes);
  // nlohmann's parser recurses per nesting level: deep text is refused first (contacto's JSON files
  // nest 5 levels).
  int depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonNesting)
        throw InputError(path.string() + ": malformed JSON: nested more than " + std::to_string(kMaxJsonNesting) +
                         " levels deep");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": malformed JSON: " + e.what());
  }
}

namespace {
void requireFiniteJson(const nlohmann::json& v, const std::string& where) {
  if (v.is_number_float() && !std::isfinite(v.get<double>()))
    throw NumericError("writeJson: non-finite number at " + (where.empty() ? std::string("<root>") : where));
  if (v.is_object())
    for (auto it = v.begin(); it != v.end(); ++it) requireFiniteJson(it.value(), where + "/" + it.key());
  if (v.is_array())
    for (std::size_t i = 0; i < v.size(); ++i) requireFiniteJson(v[i], where + "/" + std::to_string(i));
}
}  // namespace

void writeJson(const std::filesystem::path& path, const nlohmann::json& value) {
  requireFiniteJson(value, "");
  writeFileAtomically(path, [&](std::ostream& out) { out << value.dump(2) << '\n'; });
}

const nlohmann::json& requireField(const nlohmann::json& object, const std::string& key, const std::string& file,
                                   const std::string& path) {
  const std::string where = path.empty() ? key : path + "." + key;
  if (!object.is_object() || !object.contains(key)) throw InputError(file + ": " + where + ": required field is missing");
  return object.at(key);
}

double requireNumber(const nlohmann::json& object, const std::string& key, const std::string& file,
                     const std::string& path) {
  const nlohmann::json& v = requireField(object, key, file, path);
  if (!v.is_number()) throw InputError(file + ": " + (path.empty() ? key : path + "." + key) + ": expected a number");
  return v.get<double>();
}

std::string requireString(const nlohmann::json& object, const std::string& key, const std::string& file,
                          const std::string& path) {
  const nlohmann::json& v = requireField(object, key, file, path);
  if (!v.is_string()) throw InputError(file + ": " + (path.empty() ? key : path + "." + key) + ": expected a string");
  return v.get<std::string>();
}

bool requireBool(const nlohmann::json& object, const std::string& key, const std::string& file, const std::string& path) {
  const nlohmann::json& v = requireField(object, key, file, path);
  if (!v.is_boolean()) throw InputError(file + ": " + (path.empty() ? key : path + "." + key) + ": expected true or false");
  return v.get<bool>();
}

const nlohmann::json& requireArray(const nlohmann::json& object, const std::string& key, const std::string& file,
                                   const std::string& path) {
  const nlohmann::json& v = requireField(object, key, file, path);
  if (!v.is_array()) throw InputError(file + ": " + (path.empty() ? key : path + "." + key) + ": expected a list");
  return v;
}

Eigen::Vector3d vector3FromJson(const nlohmann::json& v, const std::string& what) {
  if (!v.is_array() || v.size() != 3) throw InputError(what + ": expected a list of 3 numbers");
  Eigen::Vector3d out;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!v[i].is_number()) throw InputError(what + ": expected a list of 3 numbers");
    out(static_cast<Eigen::Index>(i)) = v[i].get<double>();
  }
  return out;
}

}  // namespace contacto::io
