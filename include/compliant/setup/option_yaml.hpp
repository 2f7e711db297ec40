// Reading an options struct from a YAML map through its option table (core/option_table.hpp): the keys a map may
// hold, each value's kind and range, and which keys are required all come from the table's rows, so a file
// reader keeps no list of its own. Rows of kind kSection (a nested struct, a list of payloads) are left to the
// caller. Non-real-time; errors name the file, line and dotted key (YamlReader::fail).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "compliant/core/option_table.hpp"
#include "compliant/setup/yaml_reader.hpp"

namespace compliant {

// How a key of the map that no row names is reported.
enum class UnknownKeys {
  kList,    // "<key>: unknown key (expected one of: a, b, c)", checked before any value is read
  kTerse,   // "<key>: unknown option", checked after the values (ControllerOptions' top level)
  kIgnore,  // left alone (a gain profile, whose map the scenario overrides also write into)
};

// The keys a map may hold at its top level ("observer" for "observer.window"), in the table's order.
template <class S>
std::vector<std::string> optionKeys(const OptionTable<S>& table, const std::string& prefix = "") {
  std::vector<std::string> keys;
  for (const OptionField<S>& f : table) {
    std::string key = f.key;
    if (!prefix.empty()) {
      if (key.compare(0, prefix.size() + 1, prefix + ".") != 0) continue;
      key = key.substr(prefix.size() + 1);
    }
    key = key.substr(0, key.find('.'));
    bool seen = false;
    for (const std::string& k : keys) seen = seen || k == key;
    if (!seen) keys.push_back(key);
  }
  return keys;
}

// One value of row `f` from `node` (key `key` in errors) into `out`; n: the entries of a per-joint vector.
template <class S>
void readOptionValue(const YamlReader& r, const YAML::Node& node, const std::string& key, const OptionField<S>& f,
                     S& out, Eigen::Index n) {
  switch (f.kind) {
    case OptionKind::kDouble:
    case OptionKind::kInt: f.setNumber(out, f.scale * r.number(node, key, f.lo, f.hi)); return;
    case OptionKind::kBool: f.setNumber(out, r.boolean(node, key) ? 1.0 : 0.0); return;
    case OptionKind::kEnum: {
      std::map<std::string, int> names;  // sorted: the error lists the choices alphabetically
      for (const OptionChoice& c : f.choices) names.emplace(c.name, c.value);
      f.set_enum(out, r.choice<int>(node, key, names));
      return;
    }
    case OptionKind::kJointVector: out.*f.vector = f.scale * r.vector(node, key, n, f.lo, f.hi); return;
    case OptionKind::kVector6: out.*f.vector6 = f.scale * r.vector(node, key, 6, f.lo, f.hi); return;
    case OptionKind::kMatrix6: out.*f.matrix6 = f.scale * r.matrix6(node, key, f.lo, f.hi); return;
    case OptionKind::kString: out.*f.text = r.text(node, key); return;
    case OptionKind::kSection: return;
  }
}

// The node of row `f` in `map` (descending into "a.b"), or an undefined node; fails on a missing required key.
template <class S>
YAML::Node optionNode(const YamlReader& r, const YAML::Node& map, const std::string& key, const OptionField<S>& f) {
  const std::string path = f.key;
  const std::size_t dot = path.find('.');
  if (dot == std::string::npos) return r.child(map, key, path, f.required);
  const YAML::Node parent = r.child(map, key, path.substr(0, dot), false);
  if (!parent.IsDefined()) return parent;
  return r.child(parent, YamlReader::join(key, path.substr(0, dot)), path.substr(dot + 1), f.required);
}

// Fails with "<key>.<name>: unknown option" on the first key of `map` that no row of `table` names.
template <class S>
void rejectUnknownOptions(const YamlReader& r, const YAML::Node& map, const std::string& key,
                          const OptionTable<S>& table) {
  if (!map.IsMap()) return;
  const std::vector<std::string> keys = optionKeys(table);
  for (const auto& entry : map) {
    const std::string name = entry.first.Scalar();
    bool known = false;
    for (const std::string& k : keys) known = known || k == name;
    if (!known) r.fail(entry.first, YamlReader::join(key, name), "unknown option");
  }
}

// Every row of `table` that `map` gives, into `out` (the others keep out's values). `key`: the map's dotted key.
template <class S>
void readOptions(const YamlReader& r, const YAML::Node& map, const std::string& key, const OptionTable<S>& table,
                 S& out, Eigen::Index n, UnknownKeys unknown) {
  const std::vector<std::string> keys = optionKeys(table);
  if (unknown == UnknownKeys::kList) r.allowKeys(map, key, keys);
  for (const std::string& k : keys) {  // a sub-map spelled by dotted rows ("observer.window") allows only those
    const std::vector<std::string> inner = optionKeys(table, k);
    if (inner.empty()) continue;
    if (const YAML::Node sub = r.child(map, key, k, false); sub.IsDefined())
      r.allowKeys(sub, YamlReader::join(key, k), inner);
  }
  for (const OptionField<S>& f : table) {
    if (f.kind == OptionKind::kSection) continue;
    const YAML::Node node = optionNode(r, map, key, f);
    if (node.IsDefined()) readOptionValue(r, node, YamlReader::join(key, f.key), f, out, n);
  }
  if (unknown == UnknownKeys::kTerse) rejectUnknownOptions(r, map, key, table);
}

}  // namespace compliant
