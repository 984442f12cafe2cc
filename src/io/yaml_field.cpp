#include "contacto/io/yaml_field.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "contacto/core/error.hpp"
#include "contacto/core/input_file.hpp"
#include <yaml-cpp/depthguard.h>

namespace contacto::io {

YamlField::YamlField(YAML::Node node, std::string file, std::string path, int line)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), line_(line) {
  if (line_ < 0 && node_.IsDefined()) line_ = node_.Mark().line;
}

YamlField YamlField::parse(const std::string& text, const std::string& file) {
  if (text.size() > kMaxYamlBytes)
    throw InputError(file + ": YAML text of " + std::to_string(text.size()) + " bytes; at most " +
                     std::to_string(kMaxYamlBytes) + " accepted");
  requireTextEncoding(text, file);
  try {
    YAML::Node root = YAML::Load(withoutUtf8Bom(text));
    return YamlField(root, file, "", 0);
  } catch (const YAML::DeepRecursion& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: nested deeper than the parser's " +
                     "limit (" + std::to_string(e.depth()) + " levels)");
  } catch (const YAML::ParserException& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ": malformed YAML: " + e.msg);
  }
}

YamlField YamlField::loadFile(const std::string& path) {
  return parse(readInputFile(path, "YAML file", kMaxYamlBytes), path);
}

std::string YamlField::where() const {
  std::string w = file_ + ": " + (path_.empty() ? std::string("<document>") : path_);
  return w;
}

void YamlField::fail(const std::string& message) const {
  std::string msg = where() + ": " + message;
  if (line_ >= 0) msg += " (line " + std::to_string(line_ + 1) + ")";
  throw InputError(msg);
}

std::string YamlField::describe() const {
  if (!node_.IsDefined()) return "nothing (field missing)";
  if (node_.IsNull()) return "null";
  if (node_.IsSequence()) return "a list of " + std::to_string(node_.size()) + " items";
  if (node_.IsMap()) return "a map";
  return node_.Scalar().empty() ? std::string("an empty string") : node_.Scalar();
}

void YamlField::expected(const std::string& what) const { fail("expected " + what + ", got " + describe()); }

namespace {
std::string join(std::initializer_list<const char*> words) {
  std::string s;
  for (const char* w : words) s += (s.empty() ? "" : ", ") + std::string(w);
  return s;
}
}  // namespace

void YamlField::requireMap(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) expected("a map with fields " + join(allowed));
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    const std::string prefix = path_.empty() ? "" : path_ + ".";
    if (!kv.first.IsScalar())
      YamlField(kv.first, file_, prefix + "<key>").expected("a field name");
    const std::string key = kv.first.Scalar();
    YamlField keyField(kv.first, file_, prefix + key);
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) keyField.fail("unknown field (allowed here: " + join(allowed) + ")");
    if (!seen.insert(key).second) keyField.fail("duplicate field");
  }
}

YamlField YamlField::child(const std::string& key) const {
  const std::string p = path_.empty() ? key : path_ + "." + key;
  // A missing key of a const node is an invalid ("zombie") node whose IsMap() throws: use a plain
  // undefined node instead, so that absent fields chain (child("a").child("b")).
  if (!node_.IsDefined() || !node_.IsMap()) return YamlField(YAML::Node(YAML::NodeType::Undefined), file_, p, line_);
  YAML::Node c = node_[key];
  if (!c.IsDefined()) return YamlField(YAML::Node(YAML::NodeType::Undefined), file_, p, line_);
  return YamlField(c, file_, p, -1);
}

YamlField YamlField::required(const std::string& key) const {
  YamlField c = child(key);
  if (!c.node_.IsDefined()) c.fail("required field is missing");
  return c;
}

std::vector<std::pair<std::string, YamlField>> YamlField::entries() const {
  if (!node_.IsMap()) expected("a map");
  std::vector<std::pair<std::string, YamlField>> out;
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<key>");
    const std::string p = path_.empty() ? key : path_ + "." + key;
    if (!kv.first.IsScalar()) YamlField(kv.first, file_, p).expected("a name");
    if (!seen.insert(key).second) YamlField(kv.first, file_, p).fail("duplicate field");
    out.emplace_back(key, YamlField(kv.second, file_, p, kv.second.IsDefined() ? -1 : kv.first.Mark().line));
  }
  return out;
}

std::vector<YamlField> YamlField::items(std::size_t min_size) const {
  if (!node_.IsSequence() || node_.size() < min_size)
    expected(min_size > 0 ? "a list of at least " + std::to_string(min_size) + " items" : std::string("a list"));
  std::vector<YamlField> out;
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]", line_);
  return out;
}

double YamlField::number() const {
  if (!node_.IsDefined()) fail("required field is missing");
  if (!node_.IsScalar()) expected("a number");
  double v = 0.0;
  try {
    v = node_.as<double>();
  } catch (const YAML::Exception&) {
    expected("a number");
  }
  if (!std::isfinite(v)) expected("a finite number");
  return v;
}

double YamlField::positive() const {
  const double v = number();
  if (!(v > 0.0)) expected("a number > 0");
  return v;
}

double YamlField::nonNegative() const {
  const double v = number();
  if (!(v >= 0.0)) expected("a number >= 0");
  return v;
}

namespace {
std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

double YamlField::numberIn(double lo, double hi) const {
  const double v = number();
  if (!(v >= lo && v <= hi)) expected("a number in [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
  return v;
}

int YamlField::integer(int lo, int hi) const {
  const std::string range = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!node_.IsDefined()) fail("required field is missing");
  if (!node_.IsScalar()) expected(range);
  long long v = 0;
  try {
    v = node_.as<long long>();
  } catch (const YAML::Exception&) {
    expected(range);
  }
  if (v < lo || v > hi) expected(range);
  return static_cast<int>(v);
}

bool YamlField::boolean() const {
  if (!node_.IsDefined()) fail("required field is missing");
  if (!node_.IsScalar()) expected("true or false");
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    expected("true or false");
  }
}

std::string YamlField::string() const {
  if (!node_.IsDefined()) fail("required field is missing");
  if (!node_.IsScalar() || node_.Scalar().empty()) expected("a non-empty string");
  return node_.Scalar();
}

std::string YamlField::oneOf(std::initializer_list<const char*> choices) const {
  const std::string what = "one of " + join(choices);
  if (!node_.IsDefined()) fail("required field is missing (" + what + ")");
  if (!node_.IsScalar()) expected(what);
  const std::string s = node_.Scalar();
  for (const char* c : choices)
    if (s == c) return s;
  expected(what);
}

Eigen::VectorXd YamlField::vector(int n) const {
  if (!node_.IsSequence() || static_cast<int>(node_.size()) != n)
    expected("a list of " + std::to_string(n) + " numbers");
  Eigen::VectorXd v(n);
  const auto list = items();
  for (int i = 0; i < n; ++i) v(i) = list[static_cast<std::size_t>(i)].number();
  return v;
}

std::vector<std::string> YamlField::strings(std::size_t min_size) const {
  if (!node_.IsSequence() || node_.size() < min_size)
    expected("a list of at least " + std::to_string(min_size) + " names");
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const YamlField& item : items()) {
    out.push_back(item.string());
    if (!seen.insert(out.back()).second) item.fail("duplicate name '" + out.back() + "'");
  }
  return out;
}

}  // namespace contacto::io
