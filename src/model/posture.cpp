#include "contacto/model/posture.hpp"

#include <cmath>
#include <map>

#include <yaml-cpp/yaml.h>

#include "contacto/core/error.hpp"
#include "contacto/core/input_file.hpp"

namespace contacto {

namespace {
std::string lineOf(const YAML::Node& n) { return "line " + std::to_string(n.Mark().line + 1); }
}  // namespace

Eigen::VectorXd parsePosture(const Model& model, const std::string& yaml, const std::string& source) {
  if (yaml.size() > kMaxYamlBytes) throw InputError(source + ": posture text larger than " + std::to_string(kMaxYamlBytes) + " bytes");
  requireTextEncoding(yaml, source);
  YAML::Node doc;
  try {
    doc = YAML::Load(withoutUtf8Bom(yaml));
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": malformed YAML: " + e.what());
  }
  Eigen::VectorXd q = model.neutral();
  if (doc.IsNull()) return q;
  if (!doc.IsMap()) throw InputError(source + ": expected a map 'joint_name: angle'");
  struct MimicValue {
    std::size_t joint;
    double value;
    std::string line;
  };
  std::vector<MimicValue> mimics;
  std::map<std::string, std::string> seen;  // joint -> line of its first value
  for (const auto& kv : doc) {
    std::string name;
    try {
      name = kv.first.as<std::string>();
    } catch (const YAML::Exception&) {
      throw InputError(source + ": " + lineOf(kv.first) + ": expected a joint name as key");
    }
    const std::string where = source + ": " + lineOf(kv.first) + ": joint '" + name + "'";
    if (const auto [it, inserted] = seen.emplace(name, lineOf(kv.first)); !inserted)
      throw InputError(where + ": duplicate key (first given on " + it->second + ")");
    double value = 0;
    if (!kv.second.IsScalar()) throw InputError(where + ": expected a number");
    try {
      value = kv.second.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(where + ": expected a number, got '" + kv.second.Scalar() + "'");
    }
    if (!std::isfinite(value)) throw InputError(where + ": expected a finite number");
    if (model.hasJoint(name)) {
      q[model.jointIndex(name)] = value;
      continue;
    }
    bool known = false;
    for (std::size_t j = 0; j < model.joints().size(); ++j)
      if (model.joints()[j].name == name) {
        known = true;
        if (model.joints()[j].type == JointType::Fixed) throw InputError(where + ": fixed joint (has no angle)");
        mimics.push_back({j, value, where});
      }
    if (!known) throw InputError(where + ": unknown joint (not in " + model.sourceName() + ")");
  }
  for (const MimicValue& mv : mimics) {
    const JointInfo& j = model.joints()[mv.joint];
    const double expected = j.coordinate_scale * q[j.coordinate] + j.coordinate_bias;
    if (std::abs(expected - mv.value) > 1e-6)
      throw InputError(mv.line + ": mimic joint value " + std::to_string(mv.value) + " disagrees with its master '" +
                       j.mimic_joint + "' (expected " + std::to_string(expected) + ")");
  }
  return q;
}

Eigen::VectorXd loadPosture(const Model& model, const std::string& path) {
  return parsePosture(model, readInputFile(path, "posture file", kMaxYamlBytes), path);
}

}  // namespace contacto
