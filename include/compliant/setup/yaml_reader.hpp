// The one way this project reads YAML (controller configurations and scenario files alike): every value is
// checked for kind and range, and every error names the file, the line and the dotted key,
//   "frank.yaml:14: profiles.combined.joint_stiffness: expected 7 values, got 6".
// Non-real-time. The reader throws ConfigError by default; a caller that reports its own error type
// (ScenarioError) passes a function that throws it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <initializer_list>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "compliant/core/error.hpp"
#include "compliant/core/spatial.hpp"

namespace compliant {

// A configuration file is malformed or a value in it is out of range. An error YamlReader raises knows where:
// what() is "<source>:<line>: <key>: <message>" (no ":<line>" when the node has none, no "<key>: " for a syntax
// error), and each part is a
// field, so that a caller re-raising it elsewhere (sim/scenario_controller.cpp) need not parse the text.
class ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& what) : Error(what) {}  // no location (a file that cannot be opened)
  ConfigError(std::string source, int line, std::string key, std::string message);

  const std::string& source() const { return source_; }
  int line() const { return line_; }  // 1-based; 0 when unknown
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }  // the reason alone ("expected 7 values, got 3")

  // The text what() gives for these parts.
  static std::string format(const std::string& source, int line, const std::string& key, const std::string& message);

 private:
  std::string source_;
  int line_ = 0;
  std::string key_;
  std::string message_;
};

class YamlReader {
 public:
  using Raise = void (*)(const std::string& message);  // must throw

  explicit YamlReader(std::string source, Raise raise = nullptr);

  const std::string& source() const { return source_; }

  // Parses a whole document; a syntax error is reported with its line.
  YAML::Node parse(const std::string& text) const;

  // Throws "<source>:<line>: <key>: <what>" (the line when the node has one).
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const;
  static std::string join(const std::string& parent, const std::string& name);
  static std::string describe(const YAML::Node& node);  // 'text', a list, a map, nothing

  // parent[name]; fails when parent is not a mapping, or when a required key is missing.
  YAML::Node child(const YAML::Node& parent, const std::string& parent_key, const std::string& name,
                   bool required) const;
  // Fails on any key of `map` not in `allowed`, naming the allowed ones.
  void allowKeys(const YAML::Node& map, const std::string& key, std::initializer_list<const char*> allowed) const;
  void allowKeys(const YAML::Node& map, const std::string& key, const std::vector<std::string>& allowed) const;

  double number(const YAML::Node& node, const std::string& key, double lo = -kInf, double hi = kInf) const;
  std::string text(const YAML::Node& node, const std::string& key) const;
  bool boolean(const YAML::Node& node, const std::string& key) const;
  // A list of n numbers, or one number meaning n copies; n = 0 accepts a list of any length.
  Eigen::VectorXd vector(const YAML::Node& node, const std::string& key, Eigen::Index n = 0, double lo = -kInf,
                         double hi = kInf) const;
  Eigen::Vector3d vec3(const YAML::Node& node, const std::string& key) const;
  // 6 numbers (the diagonal) or 36 (row-major, symmetric).
  Matrix6d matrix6(const YAML::Node& node, const std::string& key, double lo, double hi) const;

  template <typename Enum>
  Enum choice(const YAML::Node& node, const std::string& key, const std::map<std::string, Enum>& options) const {
    const std::string value = text(node, key);
    const auto it = options.find(value);
    if (it != options.end()) return it->second;
    std::string names;
    for (const auto& entry : options) names += (names.empty() ? "" : ", ") + entry.first;
    fail(node, key, "expected one of " + names + ", got '" + value + "'");
  }

  static constexpr double kInf = std::numeric_limits<double>::infinity();

 private:
  std::string source_;
  Raise raise_;
};

}  // namespace compliant
