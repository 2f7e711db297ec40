#include "compliant/setup/yaml_reader.hpp"

#include <yaml-cpp/depthguard.h>  // YAML::DeepRecursion (yaml-cpp >= 0.7)

#include <algorithm>
#include <sstream>
#include <utility>

namespace compliant {

YamlReader::YamlReader(std::string source, Raise raise) : source_(std::move(source)), raise_(raise) {}

YAML::Node YamlReader::parse(const std::string& text) const {
  try {
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // its own text is only "bad file"
    const ConfigError error(source_, e.mark.line + 1, "",
                            "malformed YAML: nesting too deep (lists or maps nested beyond the parser's recursion "
                            "limit of " +
                                std::to_string(e.depth()) + ")");
    if (raise_ != nullptr) raise_(error.what());
    throw error;
  } catch (const YAML::Exception& e) {
    const ConfigError error(source_, e.mark.line + 1, "", "malformed YAML: " + e.msg);
    if (raise_ != nullptr) raise_(error.what());
    throw error;
  }
}

ConfigError::ConfigError(std::string source, int line, std::string key, std::string message)
    : Error(format(source, line, key, message)),
      source_(std::move(source)),
      line_(line),
      key_(std::move(key)),
      message_(std::move(message)) {}

std::string ConfigError::format(const std::string& source, int line, const std::string& key,
                                const std::string& message) {
  return source + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + (key.empty() ? "" : key + ": ") +
         message;
}

void YamlReader::fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
  const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  ConfigError error(source_, line, key, what);
  if (raise_ != nullptr) raise_(error.what());
  throw error;
}

std::string YamlReader::join(const std::string& parent, const std::string& name) {
  return parent.empty() ? name : parent + "." + name;
}

std::string YamlReader::describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

YAML::Node YamlReader::child(const YAML::Node& parent, const std::string& parent_key, const std::string& name,
                             bool required) const {
  if (parent.IsDefined() && !parent.IsNull() && !parent.IsMap()) fail(parent, parent_key, "expected a mapping");
  YAML::Node node = parent.IsMap() ? parent[name] : YAML::Node();
  if (required && !node.IsDefined()) fail(parent, join(parent_key, name), "required key is missing");
  return node;
}

void YamlReader::allowKeys(const YAML::Node& map, const std::string& key,
                           std::initializer_list<const char*> allowed) const {
  allowKeys(map, key, std::vector<std::string>(allowed.begin(), allowed.end()));
}

void YamlReader::allowKeys(const YAML::Node& map, const std::string& key,
                           const std::vector<std::string>& allowed) const {
  if (!map.IsMap()) fail(map, key, "expected a map, got " + describe(map));
  for (const auto& kv : map) {
    const std::string name = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(kv.first, join(key, name), "unknown key (expected one of: " + list + ")");
    }
  }
}

double YamlReader::number(const YAML::Node& node, const std::string& key, double lo, double hi) const {
  if (!node.IsScalar()) fail(node, key, "expected a number, got " + describe(node));
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(node, key, "expected a number, got " + describe(node));
  }
  if (!(value >= lo && value <= hi)) {
    std::ostringstream msg;
    msg << "expected a value in [" << lo << ", " << hi << "], got " << value;
    fail(node, key, msg.str());
  }
  return value;
}

std::string YamlReader::text(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) fail(node, key, "expected a string, got " + describe(node));
  return node.Scalar();
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& key) const {
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    fail(node, key, "expected true or false, got " + describe(node));
  }
}

Eigen::VectorXd YamlReader::vector(const YAML::Node& node, const std::string& key, Eigen::Index n, double lo,
                                   double hi) const {
  if (node.IsScalar() && n > 0) return Eigen::VectorXd::Constant(n, number(node, key, lo, hi));
  if (!node.IsSequence()) {
    fail(node, key,
         n > 0 ? "expected a number or a list of " + std::to_string(n) + " numbers, got " + describe(node)
               : "expected a list of numbers, got " + describe(node));
  }
  if (n > 0 && static_cast<Eigen::Index>(node.size()) != n) {
    fail(node, key, "expected " + std::to_string(n) + " values, got " + std::to_string(node.size()));
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
  for (std::size_t i = 0; i < node.size(); ++i) {
    v[static_cast<Eigen::Index>(i)] = number(node[i], key + "[" + std::to_string(i) + "]", lo, hi);
  }
  return v;
}

Eigen::Vector3d YamlReader::vec3(const YAML::Node& node, const std::string& key) const { return vector(node, key, 3); }

Matrix6d YamlReader::matrix6(const YAML::Node& node, const std::string& key, double lo, double hi) const {
  if (node.IsSequence() && node.size() == 36) {
    Matrix6d m;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) m(r, c) = number(node[static_cast<std::size_t>(6 * r + c)], key, -hi, hi);
    if (!m.isApprox(m.transpose(), 1e-12)) fail(node, key, "a full 6x6 gain must be symmetric");
    return m;
  }
  if (node.IsSequence() && node.size() != 6) {
    fail(node, key, "expected 6 values (the diagonal) or 36 (row-major 6x6), got " + std::to_string(node.size()));
  }
  return vector(node, key, 6, lo, hi).asDiagonal();
}

}  // namespace compliant
