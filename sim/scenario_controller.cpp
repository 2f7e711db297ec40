// The controller set-up of a scenario: config/*.yaml with the scenario's overrides (controller.options,
// .gains, .collision) merged in, then a variant's. The merged text goes through the set-up loader itself, so
// the keys, ranges and defaults are setup/'s, not a second parser's; an error it raises is re-raised naming
// the scenario's line of the offending key (found from the key the loader names).
#include "scenario_controller.hpp"

#include <fstream>
#include <sstream>
#include <vector>

#include "compliant/control/gains.hpp"

namespace compliant {

namespace {

// Maps merge key by key; any other value (a list, a scalar) replaces the one before.
void mergeInto(YAML::Node base, const YAML::Node& over) {
  for (const auto& kv : over) {
    const std::string k = kv.first.Scalar();
    if (kv.second.IsMap() && base[k].IsMap()) {
      mergeInto(base[k], kv.second);
    } else {
      base[k] = YAML::Clone(kv.second);
    }
  }
}

void apply(YAML::Node doc, const ControllerOverrides& o) {
  if (o.options.IsMap()) mergeInto(doc["options"], o.options);
  if (o.collision.IsMap()) doc["options"]["collision"] = YAML::Clone(o.collision);
  if (o.gains.IsMap())
    for (auto profile : doc["profiles"]) mergeInto(profile.second, o.gains);
}

// The loader's key path "a.b[2].c" as steps {a, b, [2], c}.
std::vector<std::string> steps(const std::string& key) {
  std::vector<std::string> out;
  std::string cur;
  for (const char ch : key) {
    if (ch == '.' || ch == '[') {
      if (!cur.empty()) out.push_back(cur);
      cur = ch == '[' ? "[" : "";
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

// Line (1-based) of the deepest node of `node` along steps[i..].
int lineAlong(const YAML::Node& node, const std::vector<std::string>& path, std::size_t i) {
  if (i < path.size()) {
    const std::string& step = path[i];
    if (step[0] == '[' && node.IsSequence()) {
      const std::size_t index = static_cast<std::size_t>(std::stoul(step.substr(1)));
      if (index < node.size()) return lineAlong(node[index], path, i + 1);
    } else if (node.IsMap() && node[step].IsDefined()) {
      return lineAlong(node[step], path, i + 1);
    }
  }
  return node.Mark().line + 1;
}

struct Located {
  int line = 0;  // 0: not in these overrides
  std::string key;
};

// Where in `o` the loader's key lies: options.collision.* in controller.collision (if given) else in
// .options; profiles.<name>.* in .gains.
Located locate(const ControllerOverrides& o, const std::vector<std::string>& path) {
  auto in = [&](const YAML::Node& node, std::size_t from, const std::string& name) -> Located {
    if (!node.IsMap()) return {};
    if (from < path.size() && !(node.IsMap() && node[path[from]].IsDefined())) return {};
    std::string key = o.key + "." + name;
    for (std::size_t i = from; i < path.size(); ++i) key += (path[i][0] == '[' ? "" : ".") + path[i];
    return {lineAlong(node, path, from), key};
  };
  if (path.size() >= 2 && path[0] == "options" && path[1] == "collision" && o.collision.IsMap())
    return in(o.collision, 2, "collision");
  if (!path.empty() && path[0] == "options") {
    if (path.size() >= 2) return in(o.options, 1, "options");
    return {};
  }
  if (path.size() >= 3 && path[0] == "profiles") return in(o.gains, 2, "gains");
  return {};
}

}  // namespace

ControllerOverrides readControllerOverrides(const YamlReader& r, const YAML::Node& block, const std::string& key) {
  ControllerOverrides o;
  o.key = key;
  for (const char* name : {"options", "gains", "collision"}) {
    const YAML::Node n = block[name];
    if (n.IsDefined() && !n.IsMap()) r.fail(n, key + "." + name, "expected a map, got " + YamlReader::describe(n));
  }
  if (block["options"].IsDefined()) o.options.reset(block["options"]);
  if (block["gains"].IsDefined()) o.gains.reset(block["gains"]);
  if (block["collision"].IsDefined()) o.collision.reset(block["collision"]);
  if (o.collision.IsMap() && o.options.IsMap() && o.options["collision"].IsDefined())
    r.fail(o.collision, key + ".collision", "given twice (also as " + key + ".options.collision): keep one");
  if (o.gains.IsMap()) {
    for (const auto& kv : o.gains) {
      const std::string name = kv.first.Scalar();
      bool known = false;
      std::string list;
      for (const OptionField<GainSet>& g : gainTable()) {  // a profile's keys (setup/'s readProfile)
        known = known || name == g.key;
        list += std::string(list.empty() ? "" : ", ") + g.key;
      }
      if (!known) r.fail(kv.first, key + ".gains." + name, "unknown key (expected one of: " + list + ")");
    }
  }
  return o;
}

namespace {

// A baseline run as published gets no override; only a collision block (the variant's, else the scenario's)
// turns its detector on, watching: reaction ignore, which leaves every command as it was.
ControllerOverrides monitorOnly(const Scenario& s, const VariantSpec* variant) {
  ControllerOverrides m;
  m.key = s.controller.key;
  YAML::Node block;
  if (s.controller.collision.IsMap()) block = s.controller.collision;
  if (s.controller.options.IsMap()) {
    const YAML::Node in_options = s.controller.options["collision"];  // undefined when absent
    if (in_options.IsDefined() && in_options.IsMap()) block = in_options;
  }
  if (variant != nullptr && variant->controller.collision.IsMap()) block = variant->controller.collision;
  if (!block.IsMap()) return m;
  m.collision = YAML::Clone(block);
  m.collision["reaction"] = "ignore";
  return m;
}

// The config with `first`, then `second` (if any), merged in, loaded; an error in an override's key names its line.
ControllerSetup loadMerged(const Scenario& s, const ControllerOverrides& first, const ControllerOverrides* second) {
  std::ifstream file(s.controller_config);
  if (!file) throw ScenarioError(s.source + ": controller.config: cannot open " + s.controller_config);
  std::stringstream text;
  text << file.rdbuf();
  YAML::Node doc;
  try {
    doc = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw ConfigError(s.controller_config + ": " + e.what());
  }
  if (!doc.IsMap() || !doc["options"].IsMap() || !doc["profiles"].IsMap())
    throw ConfigError(s.controller_config + ": expected a map with options and profiles maps (" + s.source +
                      " overrides them)");
  apply(doc, first);
  if (second != nullptr) apply(doc, *second);
  YAML::Emitter merged;
  merged << doc;
  const auto slash = s.controller_config.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string(".") : s.controller_config.substr(0, slash);
  try {
    return loadControllerSetupFromString(merged.c_str(), dir, s.controller_config);
  } catch (const ConfigError& e) {
    // The loader names the key of the merged text it rejects; no key: not one an override can own.
    if (e.key().empty() || e.source() != s.controller_config) throw;
    const std::string& loader_key = e.key();
    const std::vector<std::string> path = steps(loader_key);
    Located where;
    if (second != nullptr) where = locate(*second, path);
    if (where.line == 0) where = locate(first, path);
    if (where.line == 0) throw;  // the config's own error (the overrides do not touch that key)
    throw ScenarioError(s.source + ":" + std::to_string(where.line) + ": " + where.key + ": " + e.message() + " (as " +
                        s.controller_config + "'s " + loader_key + ")");
  }
}

}  // namespace

ControllerSetup loadScenarioControllerSetup(const Scenario& s, const VariantSpec* variant) {
  ControllerSetup plain = loadControllerSetup(s.controller_config);
  if (plain.as_published) {
    const ControllerOverrides monitor = monitorOnly(s, variant);
    return monitor.empty() ? plain : loadMerged(s, monitor, nullptr);
  }
  const bool variant_overrides = variant != nullptr && !variant->controller.empty();
  if (s.controller.empty() && !variant_overrides) return plain;
  return loadMerged(s, s.controller, variant_overrides ? &variant->controller : nullptr);
}

}  // namespace compliant
