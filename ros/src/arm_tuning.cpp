#include "compliant_control_ros/arm_tuning.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

namespace compliant::ros_bridge {

const char* const kTaskAxes[6] = {"x", "y", "z", "rx", "ry", "rz"};

namespace {

const char* const kJointGainSuffixes[] = {"_stiffness", "_damping", "_observer_L", "_observer_Lp", "_observer_Li"};

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// dynamic_reconfigure shows ASCII: the table's "N·m/rad", "1/s²" as "N*m/rad", "1/s^2".
std::string ascii(std::string text) {
  for (const auto& [from, to] : {std::pair<const char*, const char*>{"·", "*"}, {"²", "^2"}, {"⁻¹", "^-1"}}) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at))
      text.replace(at, std::string(from).size(), to);
  }
  return text;
}

// The slider of one gain: its lower bound, doc and unit from the gain table's row (gainTable(), which also
// bounds a configuration file); the upper end a generous default for a slider, at least 4x the current value,
// never past the row's own bound. `part` picks the linear (0) or angular (1) unit of a task row ("N/m, N·m/rad").
ReconfigureParam gainSlider(const std::string& name, const char* row, double generous, double value,
                            const std::string& of, const std::string& group, int part = 0) {
  const OptionField<GainSet>& f = *findOption(gainTable(), row);
  std::string unit = f.unit;
  if (const auto comma = unit.find(", "); comma != std::string::npos)
    unit = part == 0 ? unit.substr(0, comma) : unit.substr(comma + 2);
  const double max = std::min(f.hi, std::max(generous, 4.0 * value));
  return {name,  ReconfigureParam::Type::kDouble,
          f.lo,  max,
          value, ascii(std::string(f.doc) + " of " + of + (unit.empty() ? "" : " [" + unit + "]")),
          group};
}

}  // namespace

TuningLayout makeTuningLayout(const std::vector<std::string>& joints, const GainSet& g, double blend, double ramp_time,
                              const InputLimits& limits) {
  TuningLayout L;
  L.groups.push_back("motion");
  L.groups.insert(L.groups.end(), joints.begin(), joints.end());
  L.groups.push_back("task");
  L.groups.push_back("limits");
  using T = ReconfigureParam::Type;
  L.params.push_back({"ramp_time", T::kDouble, 0.0, 10.0, ramp_time,
                      "Ramp [s] over which a gain, blend or profile change set here takes effect", "motion"});
  L.params.push_back({"blend", T::kDouble, 0.0, 1.0, blend,
                      "Blend between the joint profile (0) and the task profile (1); replaces the tuned gains",
                      "motion"});
  {
    const OptionField<GainSet>& gravity = *findOption(gainTable(), "gravity_scale");
    L.params.push_back({"gravity_compensation", T::kDouble, gravity.lo, gravity.hi, g.gravity_scale,
                        ascii(std::string(gravity.doc) + " (1 on, 0 off), ramped over ramp_time"), "motion"});
  }
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    const std::string& n = joints[j];
    L.params.push_back(gainSlider(n + "_stiffness", "joint_stiffness", 2000.0, g.joint_stiffness[jj], n, n));
    L.params.push_back(gainSlider(n + "_damping", "joint_damping", 200.0, g.joint_damping[jj], n, n));
    L.params.push_back(gainSlider(n + "_observer_L", "L", 500.0, g.observer_gain[jj], n, n));
    L.params.push_back(gainSlider(n + "_observer_Lp", "Lp", 200.0, g.observer_proportional[jj], n, n));
    L.params.push_back(gainSlider(n + "_observer_Li", "Li", 1000.0, g.observer_integral[jj], n, n));
    L.params.push_back({n + "_velocity_limit", T::kDouble, 0.01, std::max(0.01, limits.max_velocity[jj]),
                        limits.max_velocity[jj],
                        "Largest velocity of " + n + " accepted in commands [rad/s] (at most the URDF limit)", n});
  }
  for (int a = 0; a < 6; ++a) {
    const bool lin = a < 3;
    const std::string axis = kTaskAxes[a];
    L.params.push_back(gainSlider("task_stiffness_" + axis, "task_stiffness", lin ? 5000.0 : 500.0,
                                  g.task_stiffness(a, a), "axis " + axis, "task", lin ? 0 : 1));
    L.params.push_back(gainSlider("task_damping_" + axis, "task_damping", lin ? 500.0 : 50.0, g.task_damping(a, a),
                                  "axis " + axis, "task", lin ? 0 : 1));
  }
  L.params.push_back({"position_limit_margin", T::kDouble, 0.0, 0.5, limits.position_margin,
                      "Commands must stay this far inside the URDF position limits [rad]", "limits"});
  return L;
}

void gainsToValues(const GainSet& g, const std::vector<std::string>& joints, ParamValues& v) {
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    v[joints[j] + "_stiffness"] = g.joint_stiffness[jj];
    v[joints[j] + "_damping"] = g.joint_damping[jj];
    v[joints[j] + "_observer_L"] = g.observer_gain[jj];
    v[joints[j] + "_observer_Lp"] = g.observer_proportional[jj];
    v[joints[j] + "_observer_Li"] = g.observer_integral[jj];
  }
  v["gravity_compensation"] = g.gravity_scale;
  for (int a = 0; a < 6; ++a) {
    v[std::string("task_stiffness_") + kTaskAxes[a]] = g.task_stiffness(a, a);
    v[std::string("task_damping_") + kTaskAxes[a]] = g.task_damping(a, a);
  }
}

void valuesToGains(const ParamValues& v, const std::vector<std::string>& joints, GainSet& g) {
  auto get = [&v](const std::string& k, double fallback) {
    const auto it = v.find(k);
    return it == v.end() ? fallback : it->second;
  };
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    g.joint_stiffness[jj] = get(joints[j] + "_stiffness", g.joint_stiffness[jj]);
    g.joint_damping[jj] = get(joints[j] + "_damping", g.joint_damping[jj]);
    g.observer_gain[jj] = get(joints[j] + "_observer_L", g.observer_gain[jj]);
    g.observer_proportional[jj] = get(joints[j] + "_observer_Lp", g.observer_proportional[jj]);
    g.observer_integral[jj] = get(joints[j] + "_observer_Li", g.observer_integral[jj]);
  }
  g.gravity_scale = get("gravity_compensation", g.gravity_scale);  // [0, 1]: tuneGains refuses the rest
  for (int a = 0; a < 6; ++a) {
    g.task_stiffness(a, a) = get(std::string("task_stiffness_") + kTaskAxes[a], g.task_stiffness(a, a));
    g.task_damping(a, a) = get(std::string("task_damping_") + kTaskAxes[a], g.task_damping(a, a));
  }
}

namespace {
// The parameter a gain-rule refusal is about: "<joint>_damping" for joint_damping[j], the task group for a
// matrix, gravity_compensation for gravity_scale; the GainSet field where no parameter sets it.
std::string parameterOf(const GainCheck& check, const std::vector<std::string>& joints) {
  const std::string field = check.field;
  const bool joint = check.index >= 0 && static_cast<std::size_t>(check.index) < joints.size();
  const std::string name = joint ? joints[static_cast<std::size_t>(check.index)] : "";
  if (joint && field == "joint_stiffness") return name + "_stiffness";
  if (joint && field == "joint_damping") return name + "_damping";
  if (joint && field == "observer_gain") return name + "_observer_L";
  if (joint && field == "observer_proportional") return name + "_observer_Lp";
  if (joint && field == "observer_integral") return name + "_observer_Li";
  if (field == "task_stiffness" || field == "task_damping") return field + "_{x,y,z,rx,ry,rz}";
  if (field == "gravity_scale") return "gravity_compensation";
  return field;
}
}  // namespace

bool tuneGains(const ParamValues& values, const std::vector<std::string>& joints, GainSet& gains, std::string& why) {
  GainSet tuned = gains;
  valuesToGains(values, joints, tuned);
  const GainCheck check = checkGains(tuned, static_cast<Eigen::Index>(joints.size()));
  if (!check) {
    why = parameterOf(check, joints) + " refused (" + check.reason + "); the arm keeps its gains";
    return false;
  }
  gains = tuned;
  return true;
}

void valuesToLimits(const ParamValues& v, const std::vector<std::string>& joints, InputLimits& lim) {
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const auto it = v.find(joints[j] + "_velocity_limit");
    if (it != v.end()) lim.max_velocity[static_cast<Eigen::Index>(j)] = it->second;
  }
  const auto m = v.find("position_limit_margin");
  if (m != v.end()) lim.position_margin = m->second;
}

void addCollisionTuning(TuningLayout& L) {
  using T = ReconfigureParam::Type;
  L.groups.push_back("collision");
  L.params.push_back({"contact_scale", T::kDouble, 0.1, 100.0, 1.0,
                      "Every collision threshold x this: raise it for intentional contact (pushing, insertion)",
                      "collision"});
  L.params.push_back({"collision_detection", T::kBool, 0.0, 1.0, 1.0,
                      "Collision detection on; off = thresholds infinite (the estimates are still published)",
                      "collision"});
}

double contactScaleOf(const ParamValues& v) {
  const auto on = v.find("collision_detection");
  if (on != v.end() && on->second < 0.5) return std::numeric_limits<double>::infinity();
  const auto k = v.find("contact_scale");
  return k != v.end() ? k->second : 1.0;
}

bool touchesGains(const std::vector<std::string>& names) {
  for (const auto& n : names) {
    if (n == "gravity_compensation") return true;
    if (n.rfind("task_stiffness_", 0) == 0 || n.rfind("task_damping_", 0) == 0) return true;
    for (const char* s : kJointGainSuffixes)
      if (endsWith(n, s)) return true;
  }
  return false;
}

}  // namespace compliant::ros_bridge
