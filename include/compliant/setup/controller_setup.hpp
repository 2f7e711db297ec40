// Loading an arm's controller set-up from YAML (non-real-time). Every value is validated; an error names
// the file, the key and the line: "frank.yaml:14: profiles.combined.joint_stiffness: expected 7 values,
// got 6". Schema (see config/gen3.yaml, config/frank.yaml):
//   urdf: <path, relative to the YAML file>
//   arms: { <name>: { base_link, tip_link } , ... }
//   options: { rotor_inertia, torque_sensor_sign, gravity_source, ... }   (ControllerOptions)
//   observer_gains: { L, Lp, Li }                                         (shared by every profile)
//   profiles: { <name>: { joint_stiffness, joint_damping, task_stiffness, task_damping [, L, Lp, Li] } }
//   initial_profile: <name>
//   blend: { joint: <profile>, task: <profile> }
//   as_published: true | false   (optional, default false: a baseline that runs exactly as written)
// A per-joint list may be a single number, meaning "the same for every joint"; a 6×6 task gain may be
// 6 numbers (the diagonal) or 36 (row-major).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "compliant/control/controller_options.hpp"
#include "compliant/control/gains.hpp"
#include "compliant/model/robot_model.hpp"
#include "compliant/setup/yaml_reader.hpp"

namespace compliant {

struct ArmSetup {
  std::string name;
  RobotModel model;
  ControllerOptions options;
  std::map<std::string, GainSet> profiles;
  std::string initial_profile;
  std::string blend_joint_profile, blend_task_profile;

  const GainSet& profile(const std::string& name) const;  // throws ConfigError naming the known ones
};

struct ControllerSetup {
  std::string source;     // the YAML file it came from
  std::string urdf_path;  // resolved
  std::vector<ArmSetup> arms;
  // A baseline run exactly as its file says (config/paper_code.yaml): whoever runs it (the scenarios) applies
  // none of its overrides and adds none of our layers; a collision detector may watch it, never act.
  bool as_published = false;

  const ArmSetup& arm(const std::string& name) const;  // throws ConfigError naming the known ones
};

// Throws ConfigError (file, line, key, reason) or ModelError (the URDF).
ControllerSetup loadControllerSetup(const std::string& yaml_path);
ControllerSetup loadControllerSetupFromString(const std::string& yaml_text, const std::string& base_dir,
                                              const std::string& source_name = "<string>");

}  // namespace compliant
