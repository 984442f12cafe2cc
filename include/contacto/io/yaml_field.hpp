#pragma once
// Validated access to a YAML document: every value is read through a YamlField that knows its file
// and its dotted field path, so that every error names both, e.g.
//   examples/hrp2_double_support.yaml: contacts.mu: expected a number > 0, got -0.3 (line 14)
// Maps are checked against their list of allowed keys (an unknown key is a typo, hence an error).
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

namespace contacto::io {

/// A YAML node with the file it came from and its field path ("contacts.mu", "intervals.boundaries[3]").
class YamlField {
 public:
  /// `line`: 0-based line for messages when the node itself has no mark (-1: take the node's).
  YamlField(YAML::Node node, std::string file, std::string path, int line = -1);

  /// Parses a whole file. InputError for an unreadable file or malformed YAML (with line and column).
  static YamlField loadFile(const std::string& path);
  /// Parses YAML text; `file` is used in messages.
  static YamlField parse(const std::string& text, const std::string& file);

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  /// True if the field is present (and not an explicit null).
  bool present() const { return node_.IsDefined() && !node_.IsNull(); }

  /// Throws InputError "<file>: <path>: <message> (line L)".
  [[noreturn]] void fail(const std::string& message) const;
  /// Throws InputError "<file>: <path>: expected <expected>, got <what this node holds>".
  [[noreturn]] void expected(const std::string& expected) const;

  /// This node must be a map whose keys are all in `allowed` (no duplicates): InputError naming the
  /// first unknown key and listing the allowed ones.
  void requireMap(std::initializer_list<const char*> allowed) const;
  /// Child field `key` of a map (may be absent: check present()).
  YamlField child(const std::string& key) const;
  /// Child field `key`; InputError "<path>.<key>: required field is missing" if absent.
  YamlField required(const std::string& key) const;
  /// Map entries (key, value) in document order; this node must be a map.
  std::vector<std::pair<std::string, YamlField>> entries() const;
  /// Items of a sequence; this node must be a sequence (of `min_size` items at least).
  std::vector<YamlField> items(std::size_t min_size = 0) const;

  /// A finite number.
  double number() const;
  /// A finite number > 0.
  double positive() const;
  /// A finite number >= 0.
  double nonNegative() const;
  /// A finite number in [lo, hi].
  double numberIn(double lo, double hi) const;
  /// An integer in [lo, hi].
  int integer(int lo, int hi) const;
  bool boolean() const;
  /// A non-empty string (scalar).
  std::string string() const;
  /// One of the given words.
  std::string oneOf(std::initializer_list<const char*> choices) const;
  /// A list of exactly n finite numbers.
  Eigen::VectorXd vector(int n) const;
  /// A list of non-empty strings (at least `min_size`, no duplicates).
  std::vector<std::string> strings(std::size_t min_size = 0) const;

  // Optional variants: the default when absent.
  double number(double fallback) const { return present() ? number() : fallback; }
  double positive(double fallback) const { return present() ? positive() : fallback; }
  double nonNegative(double fallback) const { return present() ? nonNegative() : fallback; }
  int integer(int lo, int hi, int fallback) const { return present() ? integer(lo, hi) : fallback; }
  bool boolean(bool fallback) const { return present() ? boolean() : fallback; }
  std::string string(const std::string& fallback) const { return present() ? string() : fallback; }

 private:
  std::string describe() const;
  std::string where() const;

  YAML::Node node_;
  std::string file_, path_;
  int line_ = -1;
};

}  // namespace contacto::io
