#include "compliant/sim/scenario.hpp"

#include "compliant/setup/option_yaml.hpp"
#include "compliant/setup/yaml_reader.hpp"
#include "compliant/sim/plant_options.hpp"
#include "scenario_controller.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

namespace compliant {

namespace {

[[noreturn]] void raiseScenarioError(const std::string& message) { throw ScenarioError(message); }

// The shared YAML reader, raising ScenarioError, plus the scenario's own enumerations.
struct Ctx : YamlReader {
  explicit Ctx(std::string file) : YamlReader(std::move(file), &raiseScenarioError) {}

  ObserverMode observer(const YAML::Node& n, const std::string& key) const {
    const std::string s = text(n, key);
    if (s == "off") return ObserverMode::kOff;
    if (s == "pd") return ObserverMode::kPd;
    if (s == "pid") return ObserverMode::kPid;
    fail(n, key, "expected off, pd or pid, got '" + s + "'");
  }

  // A collision contact scale: a number > 0, or inf (detection off).
  double contactScale(const YAML::Node& n, const std::string& key) const {
    if (n.IsScalar() && (n.Scalar() == "inf" || n.Scalar() == ".inf")) return kInf;
    const double k = number(n, key, 0.0);
    if (!(k > 0.0)) fail(n, key, "expected a number > 0 or inf, got " + describe(n));
    return k;
  }
};

std::string resolve(const std::string& path, const std::string& root) {
  if (path.empty() || path[0] == '/') return path;
  return root + "/" + path;
}

// plant: the rows of plantOptionTable() (keys, kinds, ranges); the preset first (it sets every realistic-effect
// key), then the file's keys override it. payload is read here; validate() checks what involves two keys.
void parsePlant(const Ctx& c, const YAML::Node& p, PlantOptions& o) {
  const OptionTable<PlantOptions>& table = plantOptionTable();
  c.allowKeys(p, "plant", optionKeys(table));
  if (p["preset"]) {
    const std::string name = c.text(p["preset"], "plant.preset");
    try {
      plantPresetFromString(name);
    } catch (const SimError&) {
      c.fail(p["preset"], "plant.preset", "expected one of " + plantPresetNames() + ", got '" + name + "'");
    }
    o.preset = name;
  }
  applyPlantPreset(o, plantPresetFromString(o.preset));
  readOptions(c, p, "plant", table, o, 7, UnknownKeys::kIgnore);
  // flexible_joints: true means the MJCF's rotors instead of the plant's own (the realistic preset's choice).
  if (p["flexible_joints"] && o.flexible_joints) {
    if (p["elastic_joints"] && o.elastic_joints)
      c.fail(p["elastic_joints"], "plant.elastic_joints", "not together with flexible_joints: true");
    o.elastic_joints = false;
  }
  if (const YAML::Node pl = p["payload"]) {
    auto one = [&](const YAML::Node& n, const std::string& key) {
      c.allowKeys(n, key, {"body", "mass", "com"});
      PayloadOptions po;
      if (!n["body"]) c.fail(n, key + ".body", "required");
      po.body = c.text(n["body"], key + ".body");
      if (!n["mass"]) c.fail(n, key + ".mass", "required");
      po.mass = c.number(n["mass"], key + ".mass", 1e-6, 100.0);
      if (n["com"]) po.com = c.vec3(n["com"], key + ".com");
      o.payloads.push_back(po);
    };
    if (pl.IsSequence()) {
      for (std::size_t i = 0; i < pl.size(); ++i) one(pl[i], "plant.payload[" + std::to_string(i) + "]");
    } else {
      one(pl, "plant.payload");
    }
  }
  try {
    validate(o);
  } catch (const SimError& e) {
    c.fail(p, "plant", e.what());
  }
}

// KEY.waypoints: a non-empty list of maps with increasing times t [s] and only the keys `allowed`;
// `parseRest(node, key, waypoint)` reads what follows t.
template <class Waypoint, class ParseRest>
std::vector<Waypoint> parseWaypoints(const Ctx& c, const YAML::Node& a, const std::string& key,
                                     std::initializer_list<const char*> allowed, ParseRest parseRest) {
  const YAML::Node w = a["waypoints"];
  if (!w || !w.IsSequence() || w.size() == 0) c.fail(a, key + ".waypoints", "expected a non-empty list");
  std::vector<Waypoint> out;
  double last = -1.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const std::string k = key + ".waypoints[" + std::to_string(i) + "]";
    c.allowKeys(w[i], k, allowed);
    Waypoint p;
    if (!w[i]["t"]) c.fail(w[i], k + ".t", "required");
    p.t = c.number(w[i]["t"], k + ".t", 0.0);
    if (p.t <= last) c.fail(w[i]["t"], k + ".t", "waypoint times must increase");
    last = p.t;
    parseRest(w[i], k, p);
    out.push_back(p);
  }
  return out;
}

void parseTarget(const Ctx& c, const YAML::Node& a, const std::string& key, ArmTargetSpec& t) {
  c.allowKeys(a, key, {"target", "waypoints", "amplitude", "frequency", "fade_in", "start", "of", "max_speed"});
  if (!a["target"]) c.fail(a, key + ".target", "required");
  const std::string kind = c.text(a["target"], key + ".target");
  if (kind == "hold") {
    t.kind = TargetKind::kHold;
  } else if (kind == "joint_waypoints") {
    t.kind = TargetKind::kJointWaypoints;
    t.joint_waypoints = parseWaypoints<JointWaypoint>(c, a, key, {"t", "q", "offset"},
                                                      [&](const YAML::Node& w, const std::string& k, JointWaypoint& p) {
                                                        p.line = w.Mark().line + 1;
                                                        p.key = k;
                                                        if (w["q"]) {
                                                          p.q = c.vector(w["q"], k + ".q", 7);
                                                        } else if (w["offset"]) {
                                                          p.q = c.vector(w["offset"], k + ".offset", 7);
                                                          p.relative = true;
                                                        } else {
                                                          c.fail(w, k, "needs q or offset");
                                                        }
                                                      });
  } else if (kind == "cartesian_waypoints") {
    t.kind = TargetKind::kCartesianWaypoints;
    t.cartesian_waypoints = parseWaypoints<CartesianWaypoint>(
        c, a, key, {"t", "offset"}, [&](const YAML::Node& w, const std::string& k, CartesianWaypoint& p) {
          if (!w["offset"]) c.fail(w, k + ".offset", "required");
          p.offset = c.vec3(w["offset"], k + ".offset");
        });
    if (a["max_speed"]) t.max_linear_speed = c.number(a["max_speed"], key + ".max_speed", 0.01, 2.0);
  } else if (kind == "sine") {
    t.kind = TargetKind::kSine;
    if (!a["amplitude"]) c.fail(a, key + ".amplitude", "required");
    t.sine_amplitude = c.vector(a["amplitude"], key + ".amplitude", 7);
    if (a["frequency"]) t.sine_frequency = c.number(a["frequency"], key + ".frequency", 0.0, 20.0);
    if (a["fade_in"]) t.sine_fade_in = c.number(a["fade_in"], key + ".fade_in", 0.0, 100.0);
    if (a["start"]) t.sine_start = c.number(a["start"], key + ".start", 0.0);
  } else if (kind == "mirror") {
    t.kind = TargetKind::kMirror;
    if (!a["of"]) c.fail(a, key + ".of", "required");
    t.mirror_of = c.text(a["of"], key + ".of");
  } else if (kind == "pin_insertion") {
    t.kind = TargetKind::kPinInsertion;
  } else if (kind == "pin_pick_insert") {
    t.kind = TargetKind::kPinPickInsert;
  } else {
    c.fail(
        a["target"], key + ".target",
        "expected hold, joint_waypoints, sine, cartesian_waypoints, mirror, pin_insertion or pin_pick_insert, got '" +
            kind + "'");
  }
}

void parsePin(const Ctx& c, const YAML::Node& p, PinInsertionSpec& s) {
  c.allowKeys(p, "pin_insertion",
              {"approach_time", "settle_time", "hover_mm", "descend_speed_mm_s", "force_threshold_n", "force_filter_hz",
               "press_mm", "entry_drop_mm", "success_depth_mm", "insert_depth_mm", "hold_time", "spiral",
               "hole_error_mm", "hole_seed", "contact_scale"});
  // Each number's key, field and accepted range [lo, hi].
  struct Field {
    const char* key;
    double PinInsertionSpec::*value;
    double lo, hi;
  };
  static constexpr Field kFields[] = {
      {"approach_time", &PinInsertionSpec::approach_time, 0.1, 60},
      {"settle_time", &PinInsertionSpec::settle_time, 0.0, 60},
      {"hover_mm", &PinInsertionSpec::hover_mm, 0.0, 100},
      {"descend_speed_mm_s", &PinInsertionSpec::descend_speed_mm_s, 0.1, 100},
      {"force_threshold_n", &PinInsertionSpec::force_threshold_n, 0.1, 100},
      {"force_filter_hz", &PinInsertionSpec::force_filter_hz, 0.1, 1000},
      {"press_mm", &PinInsertionSpec::press_mm, 0.0, 50},
      {"entry_drop_mm", &PinInsertionSpec::entry_drop_mm, 0.1, 50},
      {"success_depth_mm", &PinInsertionSpec::success_depth_mm, 0.1, 50},
      {"insert_depth_mm", &PinInsertionSpec::insert_depth_mm, 0.1, 50},
      {"hold_time", &PinInsertionSpec::hold_time, 0.0, 60},
      {"hole_error_mm", &PinInsertionSpec::hole_error_mm, 0.0, 20},
  };
  for (const Field& f : kFields) {
    if (p[f.key]) s.*f.value = c.number(p[f.key], std::string("pin_insertion.") + f.key, f.lo, f.hi);
  }
  if (p["contact_scale"]) s.contact_scale = c.contactScale(p["contact_scale"], "pin_insertion.contact_scale");
  if (p["hole_seed"])
    s.hole_seed = static_cast<std::uint32_t>(c.number(p["hole_seed"], "pin_insertion.hole_seed", 0, 4e9));
  if (const YAML::Node sp = p["spiral"]) {
    c.allowKeys(sp, "pin_insertion.spiral", {"r0_mm", "growth", "step_deg", "steps", "step_time"});
    if (sp["r0_mm"]) s.spiral_r0_mm = c.number(sp["r0_mm"], "pin_insertion.spiral.r0_mm", 0.0, 50);
    if (sp["growth"]) s.spiral_growth = c.number(sp["growth"], "pin_insertion.spiral.growth", 0.0, 10);
    if (sp["step_deg"]) s.spiral_step_deg = c.number(sp["step_deg"], "pin_insertion.spiral.step_deg", 0.1, 90);
    if (sp["steps"]) s.spiral_steps = static_cast<int>(c.number(sp["steps"], "pin_insertion.spiral.steps", 0, 10000));
    if (sp["step_time"]) s.spiral_step_time = c.number(sp["step_time"], "pin_insertion.spiral.step_time", 0.001, 10);
  }
}

void parsePick(const Ctx& c, const YAML::Node& p, PinPickSpec& s) {
  c.allowKeys(p, "pin_pick",
              {"pin_body", "fixture_body", "grasp_depth_mm", "pregrasp_mm", "lift_mm", "above_hole_mm", "retract_mm",
               "speed", "slow_speed", "open_time", "grip_time", "release_time", "open_mm", "tag_sigma_mm", "tag_seed",
               "holding_contact_scale"});
  struct Field {
    const char* key;
    double PinPickSpec::*value;
    double lo, hi;
  };
  static constexpr Field kFields[] = {
      {"grasp_depth_mm", &PinPickSpec::grasp_depth_mm, 0.0, 50},
      {"pregrasp_mm", &PinPickSpec::pregrasp_mm, 0.0, 300},
      {"lift_mm", &PinPickSpec::lift_mm, 0.0, 300},
      {"above_hole_mm", &PinPickSpec::above_hole_mm, 0.0, 300},
      {"retract_mm", &PinPickSpec::retract_mm, 0.0, 300},
      {"speed", &PinPickSpec::speed, 0.001, 1.0},
      {"slow_speed", &PinPickSpec::slow_speed, 0.001, 1.0},
      {"open_time", &PinPickSpec::open_time, 0.0, 60},
      {"grip_time", &PinPickSpec::grip_time, 0.0, 60},
      {"release_time", &PinPickSpec::release_time, 0.0, 60},
      {"open_mm", &PinPickSpec::open_mm, 0.0, 200},
      {"tag_sigma_mm", &PinPickSpec::tag_sigma_mm, 0.0, 20},
      {"holding_contact_scale", &PinPickSpec::holding_contact_scale, 1.0, 10},
  };
  for (const Field& f : kFields) {
    if (p[f.key]) s.*f.value = c.number(p[f.key], std::string("pin_pick.") + f.key, f.lo, f.hi);
  }
  if (p["pin_body"]) s.pin_body = c.text(p["pin_body"], "pin_pick.pin_body");
  if (p["fixture_body"]) s.fixture_body = c.text(p["fixture_body"], "pin_pick.fixture_body");
  if (p["tag_seed"]) s.tag_seed = static_cast<std::uint32_t>(c.number(p["tag_seed"], "pin_pick.tag_seed", 0, 4e9));
}

}  // namespace

const std::vector<std::string>& knownMetrics() {
  static const std::vector<std::string> names = {"success_rate",
                                                 "grasp_success_rate",
                                                 "insertion_depth_mm",
                                                 "min_insertion_depth_mm",
                                                 "rmse_cm_x",
                                                 "rmse_cm_y",
                                                 "rmse_cm_z",
                                                 "max_contact_force_n",
                                                 "searches",
                                                 "left_peak_deflection_mm",
                                                 "expected_deflection_mm",
                                                 "left_return_error_mm",
                                                 "right_follow_rmse_mm",
                                                 "tool_peak_deviation_mm",
                                                 "elbow_peak_displacement_mm",
                                                 "joint_return_error_rad",
                                                 "<arm>_overshoot_ratio[_<variant>]",
                                                 "<arm>_settle_s[_<variant>]",
                                                 "expected_tool_deviation_mm",
                                                 "expected_elbow_displacement_mm",
                                                 "max_torque_step_nm",
                                                 "rate_limited_cycles",
                                                 "max_tool_jump_mm",
                                                 "max_tool_error_change_mm",
                                                 "rmse_mm_<label>",
                                                 "rmse_mm_observer_<variant>",
                                                 "rmse_mm_<variant>",
                                                 "joint_rmse_rad_<variant>",
                                                 "observer_rmse_ratio",
                                                 "joint_rmse_rad",
                                                 "tool_rmse_mm",
                                                 "detection_latency_ms",
                                                 "peak_force_n_<variant>",
                                                 "backoff_mm[_<variant>]",
                                                 "false_positives",
                                                 "<arm>_hold_drift_mrad",
                                                 "<arm>_hold_excursion_mrad",
                                                 "<arm>_slip_events",
                                                 "<arm>_rest_error_rad"};
  return names;
}

Scenario loadScenario(const std::string& path, const std::string& root_in) {
  const Ctx c(path);
  std::ifstream file(path);
  if (!file) throw ScenarioError(path + ": cannot open");
  std::stringstream text;
  text << file.rdbuf();
  const YAML::Node doc = c.parse(text.str());
  std::string root = root_in;
  if (root.empty()) {
    const auto slash = path.find_last_of('/');
    root = (slash == std::string::npos ? std::string(".") : path.substr(0, slash)) + "/..";
  }
  Scenario s;
  s.source = path;
  s.plant.model_path = "models/frank.xml";
  // A scenario runs on the realistic plant unless its file says `plant.preset: ideal` (issue 10).
  // PlantOptions' own default stays the ideal plant, the plain MuJoCo model that unit tests build on.
  s.plant.preset = "realistic";
  c.allowKeys(
      doc, "",
      {"name", "description", "duration", "repetitions", "log_decimation", "controller", "plant", "initial", "arms",
       "pin_insertion", "pin_pick", "disturbances", "obstacle", "schedule", "variants", "metrics", "metric_options"});
  if (!doc["name"]) c.fail(doc, "name", "required");
  s.name = c.text(doc["name"], "name");
  if (doc["description"]) s.description = c.text(doc["description"], "description");
  if (!doc["duration"]) c.fail(doc, "duration", "required");
  s.duration = c.number(doc["duration"], "duration", 0.001, 3600);
  if (doc["repetitions"]) s.repetitions = static_cast<int>(c.number(doc["repetitions"], "repetitions", 1, 1000));
  if (doc["log_decimation"])
    s.log_decimation = static_cast<int>(c.number(doc["log_decimation"], "log_decimation", 1, 100000));

  if (const YAML::Node n = doc["controller"]) {
    c.allowKeys(n, "controller",
                {"config", "profile", "observer", "gains", "torque_rate_limit", "null_space_projection",
                 "motor_angle_from_torque", "collision", "options"});
    s.controller = readControllerOverrides(c, n, "controller");
    if (n["motor_angle_from_torque"])
      s.motor_angle_from_torque = c.boolean(n["motor_angle_from_torque"], "controller.motor_angle_from_torque") ? 1 : 0;
    if (n["config"]) s.controller_config = c.text(n["config"], "controller.config");
    if (n["profile"]) s.profile = c.text(n["profile"], "controller.profile");
    if (n["observer"]) s.observer = c.observer(n["observer"], "controller.observer");
    if (n["torque_rate_limit"])
      s.torque_rate_limit = c.number(n["torque_rate_limit"], "controller.torque_rate_limit", 1e-3);
    if (n["null_space_projection"]) {
      s.null_space_projection = c.boolean(n["null_space_projection"], "controller.null_space_projection");
      s.null_space_set = true;
    }
  }
  if (doc["plant"]) {
    parsePlant(c, doc["plant"], s.plant);
  } else {
    applyPlantPreset(s.plant, plantPresetFromString(s.plant.preset));
  }
  s.plant.model_path = resolve(s.plant.model_path, root);
  s.controller_config = resolve(s.controller_config, root);

  if (const YAML::Node n = doc["initial"]) {
    if (!n.IsMap()) c.fail(n, "initial", "expected a map, got " + c.describe(n));
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (k == "keyframe") {
        s.keyframe = c.text(kv.second, "initial.keyframe");
      } else if (k == "left" || k == "right") {
        s.initial[k] = c.vector(kv.second, "initial." + k, 7);
      } else {
        c.fail(kv.first, "initial." + k, "unknown key (expected one of: keyframe, left, right)");
      }
    }
  }
  if (const YAML::Node n = doc["arms"]) {
    c.allowKeys(n, "arms", {"left", "right"});
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      ArmTargetSpec t;
      parseTarget(c, kv.second, "arms." + k, t);
      if (t.kind == TargetKind::kPinInsertion) {
        s.has_pin_insertion = true;
        s.pin.arm = k;
      }
      if (t.kind == TargetKind::kPinPickInsert) {  // the free pin of models/frank_pick.xml
        s.has_pin_pick = true;
        s.pin.arm = k;
        s.pin.tip_site = "pin_tip";
        s.pin.pin_body = "pin";
      }
      if (t.kind == TargetKind::kMirror && (t.mirror_of == k || (t.mirror_of != "left" && t.mirror_of != "right"))) {
        c.fail(kv.second["of"], "arms." + k + ".of", "expected the other arm, got '" + t.mirror_of + "'");
      }
      s.targets[k] = t;
    }
  }
  if (doc["pin_insertion"]) {
    if (!s.has_pin_insertion && !s.has_pin_pick)
      c.fail(doc["pin_insertion"], "pin_insertion", "given, but no arm has target: pin_insertion or pin_pick_insert");
    parsePin(c, doc["pin_insertion"], s.pin);
  }
  if (doc["pin_pick"]) {
    if (!s.has_pin_pick) c.fail(doc["pin_pick"], "pin_pick", "given, but no arm has target: pin_pick_insert");
    parsePick(c, doc["pin_pick"], s.pick);
  }
  if (const YAML::Node n = doc["disturbances"]) {
    if (!n.IsSequence()) c.fail(n, "disturbances", "expected a list, got " + c.describe(n));
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string k = "disturbances[" + std::to_string(i) + "]";
      c.allowKeys(n[i], k, {"body", "force", "offset", "start", "end"});
      DisturbanceSpec d;
      for (const char* req : {"body", "force", "start", "end"})
        if (!n[i][req]) c.fail(n[i], k + "." + req, "required");
      d.body = c.text(n[i]["body"], k + ".body");
      d.force = c.vec3(n[i]["force"], k + ".force");
      if (n[i]["offset"]) d.offset = c.vec3(n[i]["offset"], k + ".offset");
      d.start = c.number(n[i]["start"], k + ".start", 0.0);
      d.end = c.number(n[i]["end"], k + ".end", d.start);
      s.disturbances.push_back(d);
    }
  }
  if (const YAML::Node n = doc["obstacle"]) {
    c.allowKeys(n, "obstacle", {"body", "appear", "hidden_offset"});
    for (const char* req : {"body", "appear", "hidden_offset"})
      if (!n[req]) c.fail(n, std::string("obstacle.") + req, "required");
    s.has_obstacle = true;
    s.obstacle.body = c.text(n["body"], "obstacle.body");
    s.obstacle.appear = c.number(n["appear"], "obstacle.appear", 0.0);
    s.obstacle.hidden_offset = c.vec3(n["hidden_offset"], "obstacle.hidden_offset");
  }
  if (const YAML::Node n = doc["schedule"]) {
    if (!n.IsSequence()) c.fail(n, "schedule", "expected a list, got " + c.describe(n));
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string k = "schedule[" + std::to_string(i) + "]";
      c.allowKeys(n[i], k, {"t", "arm", "profile", "blend", "ramp", "label", "contact_scale"});
      ScheduleEvent e;
      if (!n[i]["t"]) c.fail(n[i], k + ".t", "required");
      e.t = c.number(n[i]["t"], k + ".t", 0.0);
      if (n[i]["arm"]) {
        e.arm = c.text(n[i]["arm"], k + ".arm");
        if (e.arm != "left" && e.arm != "right" && e.arm != "both")
          c.fail(n[i]["arm"], k + ".arm", "expected left, right or both, got '" + e.arm + "'");
      }
      if (n[i]["profile"]) e.profile = c.text(n[i]["profile"], k + ".profile");
      if (n[i]["blend"]) e.blend = c.number(n[i]["blend"], k + ".blend", 0.0, 1.0);
      if (n[i]["contact_scale"]) e.contact_scale = c.contactScale(n[i]["contact_scale"], k + ".contact_scale");
      if (!e.profile.empty() && e.blend >= 0.0) c.fail(n[i], k, "needs at most one of profile or blend");
      if (e.profile.empty() && e.blend < 0.0 && e.contact_scale <= 0.0)
        c.fail(n[i], k, "needs one of profile, blend or contact_scale");
      if (n[i]["ramp"]) e.ramp = c.number(n[i]["ramp"], k + ".ramp", 0.0, 100.0);
      if (n[i]["label"]) e.label = c.text(n[i]["label"], k + ".label");
      if (!s.schedule.empty() && e.t < s.schedule.back().t)
        c.fail(n[i]["t"], k + ".t", "schedule times must not decrease");
      s.schedule.push_back(e);
    }
  }
  if (const YAML::Node n = doc["variants"]) {
    if (!n.IsSequence()) c.fail(n, "variants", "expected a list, got " + c.describe(n));
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string k = "variants[" + std::to_string(i) + "]";
      c.allowKeys(n[i], k, {"name", "observer", "friction_scale", "collision_reaction", "controller"});
      VariantSpec v;
      if (!n[i]["name"]) c.fail(n[i], k + ".name", "required");
      v.name = c.text(n[i]["name"], k + ".name");
      if (n[i]["observer"]) v.observer = c.observer(n[i]["observer"], k + ".observer");
      if (n[i]["friction_scale"])
        v.friction_scale = c.number(n[i]["friction_scale"], k + ".friction_scale", 0.0, 100.0);
      if (n[i]["collision_reaction"]) {
        v.collision_reaction = c.text(n[i]["collision_reaction"], k + ".collision_reaction");
        if (v.collision_reaction != "ignore" && v.collision_reaction != "stop" && v.collision_reaction != "float" &&
            v.collision_reaction != "retract")
          c.fail(n[i]["collision_reaction"], k + ".collision_reaction",
                 "expected ignore, stop, float or retract, got '" + v.collision_reaction + "'");
      }
      if (const YAML::Node vc = n[i]["controller"]) {
        c.allowKeys(vc, k + ".controller", {"options", "gains", "collision"});
        v.controller = readControllerOverrides(c, vc, k + ".controller");
      }
      s.variants.push_back(v);
    }
  }
  if (const YAML::Node n = doc["metrics"]) {
    if (!n.IsSequence()) c.fail(n, "metrics", "expected a list of names, got " + c.describe(n));
    for (std::size_t i = 0; i < n.size(); ++i) s.metrics.push_back(c.text(n[i], "metrics[" + std::to_string(i) + "]"));
  }
  if (const YAML::Node n = doc["metric_options"]) {
    c.allowKeys(n, "metric_options", {"return_delay", "rmse_window_start", "rmse_window_length", "settle_time"});
    if (n["return_delay"]) s.return_delay = c.number(n["return_delay"], "metric_options.return_delay", 0.0);
    if (n["rmse_window_start"])
      s.rmse_window_start = c.number(n["rmse_window_start"], "metric_options.rmse_window_start", 0.0);
    if (n["rmse_window_length"])
      s.rmse_window_length = c.number(n["rmse_window_length"], "metric_options.rmse_window_length", 0.001);
    if (n["settle_time"]) s.settle_time = c.number(n["settle_time"], "metric_options.settle_time", 0.0);
  }
  // The overrides are checked by the set-up loader now, not at the first run.
  if (!s.controller.empty()) loadScenarioControllerSetup(s);
  for (const VariantSpec& v : s.variants)
    if (!v.controller.empty()) loadScenarioControllerSetup(s, &v);
  return s;
}

void checkJointWaypoints(const std::string& source, const std::string& arm, const ArmTargetSpec& spec,
                         const RobotModel& model, const Eigen::VectorXd& q0) {
  if (spec.kind != TargetKind::kJointWaypoints) return;
  const auto n = static_cast<Eigen::Index>(model.dof());
  for (std::size_t i = 0; i < spec.joint_waypoints.size(); ++i) {
    const JointWaypoint& w = spec.joint_waypoints[i];
    const std::string key = (w.key.empty() ? "arms." + arm + ".waypoints[" + std::to_string(i) + "]" : w.key) +
                            (w.relative ? ".offset" : ".q");
    std::ostringstream where;
    where << source;
    if (w.line > 0) where << ":" << w.line;
    if (w.q.size() != n || (w.relative && q0.size() != n)) {
      throw ScenarioError(where.str() + ": " + key + ": expected " + std::to_string(n) + " values, got " +
                          std::to_string(w.q.size()));
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      if (model.isContinuous(static_cast<std::size_t>(j))) continue;
      const double q = w.relative ? q0[j] + w.q[j] : w.q[j];
      const double lo = model.lowerLimits()[j], hi = model.upperLimits()[j];
      if (!(q >= lo && q <= hi)) {
        std::ostringstream s;
        s << where.str() << ": " << key << ": " << model.jointNames()[static_cast<std::size_t>(j)] << " = " << q
          << " rad" << (w.relative ? " (initial + offset)" : "") << " outside the limits [" << lo << ", " << hi
          << "] of the arm's model";
        throw ScenarioError(s.str());
      }
    }
  }
}

}  // namespace compliant
