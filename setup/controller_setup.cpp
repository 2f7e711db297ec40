#include "compliant/setup/controller_setup.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compliant/setup/option_yaml.hpp"

namespace compliant {
namespace {

using Reader = YamlReader;

CollisionThresholds readThresholdSet(const Reader& r, const YAML::Node& node, const std::string& k, Eigen::Index n,
                                     CollisionThresholds t) {
  readOptions(r, node, k, collisionThresholdTable(), t, n, UnknownKeys::kList);
  if (t.joint.size() != n) {
    r.fail(node, k + ".joint", "required for an arm of " + std::to_string(n) + " joints (the default is the Gen3's 7)");
  }
  return t;
}

// options.collision: the rows of collisionOptionTable(), its thresholds those of collisionDetectorOptionTable()
// with the rest and moving sets of collisionThresholdTable().
CollisionOptions readCollision(const Reader& r, const YAML::Node& node, const std::string& k, Eigen::Index n) {
  CollisionOptions c;
  readOptions(r, node, k, collisionOptionTable(), c, n, UnknownKeys::kList);
  const YAML::Node t = r.child(node, k, "thresholds", false);
  const std::string tk = Reader::join(k, "thresholds");
  CollisionDetectorOptions& d = c.thresholds;
  if (t.IsDefined()) readOptions(r, t, tk, collisionDetectorOptionTable(), d, n, UnknownKeys::kList);
  const YAML::Node rest = t.IsDefined() ? r.child(t, tk, "rest", false) : YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node moving = t.IsDefined() ? r.child(t, tk, "moving", false) : YAML::Node(YAML::NodeType::Undefined);
  if (rest.IsDefined()) {
    d.rest = readThresholdSet(r, rest, tk + ".rest", n, d.rest);
  } else if (c.enabled && d.rest.joint.size() != n) {
    r.fail(node, tk + ".rest.joint",
           "required for an arm of " + std::to_string(n) + " joints (the default is the Gen3's 7)");
  }
  if (moving.IsDefined()) {
    d.moving = readThresholdSet(r, moving, tk + ".moving", n, d.moving);
  } else if (c.enabled && d.moving.joint.size() != n) {
    r.fail(node, tk + ".moving.joint",
           "required for an arm of " + std::to_string(n) + " joints (the default is the Gen3's 7)");
  }
  return c;
}

// options: the rows of controllerOptionTable(); its sections (collision, limits, damping_design) their own
// tables. Beyond a row's range: torque_sensor_sign is 1 or -1, max_period at least nominal_period, and the joint
// stiffness is required by the options that use it.
ControllerOptions readOptions(const Reader& r, const YAML::Node& node, Eigen::Index n) {
  ControllerOptions o;
  const std::string k = "options";
  auto get = [&](const char* name) { return r.child(node, k, name, false); };
  auto key = [&](const char* name) { return Reader::join(k, name); };
  readOptions(r, node, k, controllerOptionTable(), o, n, UnknownKeys::kIgnore);
  if (auto v = get("torque_sensor_sign"); v.IsDefined() && o.torque_sensor_sign != 1.0 && o.torque_sensor_sign != -1.0)
    r.fail(v, key("torque_sensor_sign"), "expected 1 or -1");
  if (auto v = get("max_period"); v.IsDefined()) r.number(v, key("max_period"), o.nominal_period, 10);
  if ((o.flexible_joint_offset || o.motor_angle_from_torque) && o.joint_stiffness.size() == 0) {
    r.fail(node, key("joint_stiffness"), "required when flexible_joint_offset or motor_angle_from_torque is true");
  }
  if (auto v = get("collision"); v.IsDefined()) o.collision = readCollision(r, v, key("collision"), n);
  if (auto v = get("limits"); v.IsDefined())
    readOptions(r, v, key("limits"), powerForceLimitTable(), o.limits, n, UnknownKeys::kList);
  if (auto v = get("damping_design"); v.IsDefined())
    readOptions(r, v, key("damping_design"), dampingDesignOptionTable(), o.damping_design, n, UnknownKeys::kList);
  rejectUnknownOptions(r, node, k, controllerOptionTable());
  return o;
}

// The gain rules of every door (checkGains, gains.hpp: signs, PSD task matrices, a stable observer, scales in
// [0, 1]) beyond what the table's ranges already refused while reading: a refusal names the key in the file,
// "profiles.soft.task_stiffness: not positive semi-definite (eigenvalue -3)".
void requireGainRules(const Reader& r, const YAML::Node& node, const std::string& k, const GainSet& g, Eigen::Index n) {
  const GainCheck check = checkGains(g, n);
  if (check) return;
  const std::string index = check.index >= 0 ? "[" + std::to_string(check.index) + "]" : "";
  const YAML::Node at = r.child(node, k, check.key, false);
  r.fail(at.IsDefined() ? at : node, Reader::join(k, check.key) + index, check.detail);
}

// The observer gains' rows of gainTable() (L, Lp, Li), required in observer_gains, optional in a profile.
void readObserverGains(const Reader& r, const YAML::Node& node, const std::string& k, GainSet& g, Eigen::Index n,
                       bool required) {
  for (const OptionField<GainSet>& f : gainTable()) {
    if (f.vector != &GainSet::observer_gain && f.vector != &GainSet::observer_proportional &&
        f.vector != &GainSet::observer_integral)
      continue;
    if (auto v = r.child(node, k, f.key, required); v.IsDefined()) readOptionValue(r, v, k + "." + f.key, f, g, n);
  }
  requireGainRules(r, node, k, g, n);
}

// A profile: the rows of gainTable() over the shared observer gains (other keys are ignored).
GainSet readProfile(const Reader& r, const YAML::Node& node, const std::string& k, const GainSet& observer,
                    Eigen::Index n) {
  GainSet g = observer;
  readOptions(r, node, k, gainTable(), g, n, UnknownKeys::kIgnore);
  readObserverGains(r, node, k, g, n, false);
  return g;
}

}  // namespace

const GainSet& ArmSetup::profile(const std::string& profile_name) const {
  const auto it = profiles.find(profile_name);
  if (it != profiles.end()) return it->second;
  std::string names;
  for (const auto& [known, g] : profiles) names += (names.empty() ? "" : ", ") + known;
  throw ConfigError("arm '" + name + "' has no gain profile '" + profile_name + "'; profiles are: " + names);
}

const ArmSetup& ControllerSetup::arm(const std::string& name) const {
  std::string names;
  for (const ArmSetup& a : arms) {
    if (a.name == name) return a;
    names += (names.empty() ? "" : ", ") + a.name;
  }
  throw ConfigError(source + ": no arm '" + name + "'; arms are: " + names);
}

ControllerSetup loadControllerSetupFromString(const std::string& yaml_text, const std::string& base_dir,
                                              const std::string& source_name) {
  Reader r(source_name);
  const YAML::Node root = r.parse(yaml_text);
  if (!root.IsMap()) r.fail(root, "<document>", "expected a mapping at the top level");

  ControllerSetup setup;
  setup.source = source_name;
  const std::filesystem::path urdf = r.text(r.child(root, "", "urdf", true), "urdf");
  setup.urdf_path = (urdf.is_absolute() ? urdf : std::filesystem::path(base_dir) / urdf).lexically_normal().string();
  std::ifstream urdf_file(setup.urdf_path);
  if (!urdf_file) r.fail(root["urdf"], "urdf", "cannot open '" + setup.urdf_path + "'");
  std::stringstream urdf_xml;
  urdf_xml << urdf_file.rdbuf();

  if (const YAML::Node p = r.child(root, "", "as_published", false); p.IsDefined())
    setup.as_published = r.boolean(p, "as_published");
  const YAML::Node arms = r.child(root, "", "arms", true);
  if (!arms.IsMap() || arms.size() == 0) r.fail(arms, "arms", "expected a mapping of arm names");
  for (const auto& entry : arms) {
    const std::string name = entry.first.Scalar();
    const std::string k = "arms." + name;
    const YAML::Node arm = entry.second;
    const std::string base = r.text(r.child(arm, k, "base_link", true), k + ".base_link");
    const std::string tip = r.text(r.child(arm, k, "tip_link", true), k + ".tip_link");
    RobotModel model = [&] {
      try {
        return RobotModel::fromUrdfString(urdf_xml.str(), base, tip);
      } catch (const ModelError& e) {
        r.fail(arm, k, std::string(setup.urdf_path) + ": " + e.what());
      }
    }();
    const auto n = static_cast<Eigen::Index>(model.dof());
    ControllerOptions options = readOptions(r, r.child(root, "", "options", true), n);
    GainSet observer(n);
    readObserverGains(r, r.child(root, "", "observer_gains", true), "observer_gains", observer, n, true);

    std::map<std::string, GainSet> profiles;
    const YAML::Node profile_nodes = r.child(root, "", "profiles", true);
    if (!profile_nodes.IsMap() || profile_nodes.size() == 0) r.fail(profile_nodes, "profiles", "expected a mapping");
    for (const auto& p : profile_nodes) {
      const std::string pname = p.first.Scalar();
      profiles.emplace(pname, readProfile(r, p.second, "profiles." + pname, observer, n));
    }
    ArmSetup a{name, std::move(model), std::move(options), std::move(profiles), "", "", ""};
    auto profile_name = [&](const YAML::Node& node, const std::string& key) {
      const std::string value = r.text(node, key);
      if (!a.profiles.count(value)) r.fail(node, key, "no profile named '" + value + "'");
      return value;
    };
    a.initial_profile = profile_name(r.child(root, "", "initial_profile", true), "initial_profile");
    const YAML::Node blend = r.child(root, "", "blend", false);
    a.blend_joint_profile =
        blend.IsDefined() ? profile_name(r.child(blend, "blend", "joint", true), "blend.joint") : a.initial_profile;
    a.blend_task_profile =
        blend.IsDefined() ? profile_name(r.child(blend, "blend", "task", true), "blend.task") : a.initial_profile;
    setup.arms.push_back(std::move(a));
  }
  return setup;
}

ControllerSetup loadControllerSetup(const std::string& yaml_path) {
  std::ifstream file(yaml_path);
  if (!file) throw ConfigError("cannot open controller configuration '" + yaml_path + "'");
  std::stringstream text;
  text << file.rdbuf();
  return loadControllerSetupFromString(text.str(), std::filesystem::path(yaml_path).parent_path().string(), yaml_path);
}

}  // namespace compliant
