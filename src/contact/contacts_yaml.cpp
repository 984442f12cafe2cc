#include "contacto/contact/contacts_yaml.hpp"

#include <cmath>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "contacto/core/error.hpp"
#include "contacto/core/input_file.hpp"

namespace contacto {

namespace {

std::string lineOf(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : std::string();
}

[[noreturn]] void fail(const std::string& path, const std::string& field, const YAML::Node& node,
                       const std::string& what) {
  throw InputError(path + ": " + field + lineOf(node) + ": " + what);
}

double readNumber(const std::string& path, const std::string& field, const YAML::Node& node) {
  if (!node.IsScalar()) fail(path, field, node, "expected a number");
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(path, field, node, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(path, field, node, "expected a finite number, got '" + node.Scalar() + "'");
  // Points, normals and origins are in metres in a link frame: beyond 1 km they are not a robot's
  // and the FED parametrization's rank test loses its precision.
  if (!(std::abs(v) <= 1e3)) fail(path, field, node, "expected a number in [-1000, 1000], got '" + node.Scalar() + "'");
  return v;
}

Eigen::Vector3d readVector3(const std::string& path, const std::string& field, const YAML::Node& node) {
  if (!node.IsSequence() || node.size() != 3)
    fail(path, field, node, "expected a list of 3 numbers [x, y, z]");
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) v(static_cast<Eigen::Index>(i)) = readNumber(path, field + "[" + std::to_string(i) + "]", node[i]);
  return v;
}

YAML::Node requireField(const std::string& path, const std::string& surface, const YAML::Node& map,
                        const std::string& key) {
  const YAML::Node n = map[key];
  if (!n) fail(path, surface + "." + key, map, "missing field");
  return n;
}

}  // namespace

std::vector<ContactSurface> loadContactSurfaces(const std::string& path, double mu) {
  return parseContactSurfaces(readInputFile(path, "contacts file", kMaxYamlBytes), path, mu);
}

std::vector<ContactSurface> parseContactSurfaces(const std::string& text, const std::string& path, double mu) {
  if (!std::isfinite(mu) || !(mu > 0.0))
    throw InputError(path + ": mu: expected a finite friction coefficient > 0, got " + std::to_string(mu));
  requireTextEncoding(text, path);
  YAML::Node root;
  try {
    root = YAML::Load(withoutUtf8Bom(text));
  } catch (const YAML::ParserException& e) {
    throw InputError(path + ": line " + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap() || root.size() == 0)
    throw InputError(path + ": expected a map of contact surfaces (name: {link, surface_origin, outward_normal, corners})");

  std::vector<ContactSurface> out;
  std::set<std::string> names;
  for (const auto& entry : root) {
    if (!entry.first.IsScalar()) fail(path, "<surface name>", entry.first, "expected a surface name");
    const std::string name = entry.first.Scalar();
    const YAML::Node& s = entry.second;
    if (!names.insert(name).second) fail(path, name, entry.first, "duplicate surface name");
    if (!s.IsMap()) fail(path, name, s, "expected a map with link, surface_origin, outward_normal, corners");
    std::set<std::string> keys;
    for (const auto& kv : s) {
      if (!kv.first.IsScalar()) fail(path, name + ".<key>", kv.first, "expected a field name");
      const std::string key = kv.first.Scalar();
      if (!keys.insert(key).second) fail(path, name + "." + key, kv.first, "duplicate field");
      if (key != "link" && key != "surface_origin" && key != "outward_normal" && key != "corners")
        fail(path, name + "." + key, kv.first,
             "unknown field (expected link, surface_origin, outward_normal, corners)");
    }
    const YAML::Node link = requireField(path, name, s, "link");
    if (!link.IsScalar() || link.Scalar().empty()) fail(path, name + ".link", link, "expected a link name");
    const Eigen::Vector3d origin = readVector3(path, name + ".surface_origin", requireField(path, name, s, "surface_origin"));
    const YAML::Node normalNode = requireField(path, name, s, "outward_normal");
    const Eigen::Vector3d normal = readVector3(path, name + ".outward_normal", normalNode);
    if (!(normal.norm() > 1e-12)) fail(path, name + ".outward_normal", normalNode, "expected a vector of non-zero length");
    const YAML::Node corners = requireField(path, name, s, "corners");
    if (!corners.IsSequence() || corners.size() == 0)
      fail(path, name + ".corners", corners, "expected a non-empty list of points [x, y, z]");
    Eigen::Matrix3Xd points(3, static_cast<Eigen::Index>(corners.size()));
    for (std::size_t i = 0; i < corners.size(); ++i)
      points.col(static_cast<Eigen::Index>(i)) = readVector3(path, name + ".corners[" + std::to_string(i) + "]", corners[i]);
    out.push_back(makeContactSurface(name, link.Scalar(), mu, points, normal, origin, path));
  }
  return out;
}

ContactSet loadContactSet(const std::string& path, const ContactSetOptions& options) {
  std::vector<ContactSurface> all = loadContactSurfaces(path, options.mu);
  std::vector<ContactSurface> chosen;
  if (options.surfaces.empty()) {
    chosen = std::move(all);
  } else {
    for (const std::string& want : options.surfaces) {
      bool found = false;
      for (const ContactSurface& s : all)
        if (s.name == want) {
          chosen.push_back(s);
          found = true;
        }
      if (!found) throw InputError(path + ": surfaces: no contact surface named '" + want + "' in the file");
    }
  }
  if (!std::isfinite(options.scale) || !(options.scale > 0.0))
    throw InputError(path + ": scale: expected a finite factor > 0, got " + std::to_string(options.scale));
  if (options.scale != 1.0)
    for (ContactSurface& s : chosen) s = scaledAboutCentroid(s, options.scale);
  return ContactSet(std::move(chosen), options.root, path);
}

}  // namespace contacto
