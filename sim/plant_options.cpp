// PlantOptions: the Gen3 defaults, the presets, the MJCF an option set loads (mujoco_plant.hpp).
#include <cmath>
#include <string>

#include "compliant/sim/mujoco_plant.hpp"

namespace compliant {
namespace {

// A per-joint Gen3 value: `proximal` on J1-J4, `wrist` on J5-J7.
Eigen::VectorXd gen3PerJoint(double proximal, double wrist) {
  Eigen::VectorXd v(7);
  v << proximal, proximal, proximal, proximal, wrist, wrist, wrist;
  return v;
}

}  // namespace

Eigen::VectorXd gen3DefaultCoulomb() { return gen3PerJoint(3.0, 1.25); }
Eigen::VectorXd gen3DefaultViscous() { return gen3PerJoint(2.416, 1.1); }
Eigen::VectorXd gen3DefaultJointStiffness() { return gen3PerJoint(4000, 3500); }
Eigen::VectorXd gen3DefaultSpringDamping() { return gen3PerJoint(1.6, 1.11); }

PlantPreset plantPresetFromString(const std::string& name) {
  if (name == "ideal") return PlantPreset::kIdeal;
  if (name == "realistic") return PlantPreset::kRealistic;
  throw SimError("plant.preset: expected ideal or realistic, got '" + name + "'");
}

void applyPlantPreset(PlantOptions& o, PlantPreset preset) {
  const PlantOptions ideal;
  o.flexible_joints = false;
  o.elastic_joints = false;
  o.mass_variation = ideal.mass_variation;
  o.com_offset = ideal.com_offset;
  o.inertia_variation = ideal.inertia_variation;
  o.cable_mass = ideal.cable_mass;
  o.distributed_gripper = ideal.distributed_gripper;
  o.joint_stiffness_variation = ideal.joint_stiffness_variation;
  o.latency_cycles = ideal.latency_cycles;
  o.period_jitter = ideal.period_jitter;
  o.lost_cycle_rate = ideal.lost_cycle_rate;
  o.torque_offset_std = ideal.torque_offset_std;
  o.torque_drift_std = ideal.torque_drift_std;
  o.encoder_resolution = ideal.encoder_resolution;
  o.velocity_filter_hz = ideal.velocity_filter_hz;
  o.stiction = ideal.stiction;
  o.breakaway_ratio = ideal.breakaway_ratio;
  o.stribeck_decay_velocity = ideal.stribeck_decay_velocity;
  o.presliding = ideal.presliding;
  o.stick_velocity = ideal.stick_velocity;
  o.load_friction = ideal.load_friction;
  o.friction_variation = ideal.friction_variation;
  if (preset == PlantPreset::kIdeal) return;
  // The realistic defaults; the source or the reasoning of each is in sim/README.md ("The realistic plant").
  o.elastic_joints = true;  // the flexible plant's rotor + spring, integrated here at one step per period
  o.mass_variation = 0.10;
  o.com_offset = 0.010;
  o.inertia_variation = 0.20;
  o.cable_mass = 0.03;
  o.distributed_gripper = true;
  o.joint_stiffness_variation = 0.25;
  o.latency_cycles = 1;
  o.period_jitter = 50e-6;
  o.lost_cycle_rate = 1e-3;
  o.torque_offset_std = 0.3;
  o.torque_drift_std = 0.002;
  o.encoder_resolution = 2.0 * M_PI / 262144.0;  // 18 bit per turn
  o.velocity_filter_hz = 100.0;
  o.stiction = true;
  o.breakaway_ratio = 1.2;
  o.stribeck_decay_velocity = 0.02;
  o.presliding = 5e-5;
  o.stick_velocity = 1e-3;
  o.load_friction = 0.05;
  o.friction_variation = 0.20;
}

std::string plantModelPath(const PlantOptions& options) {
  if (!options.flexible_joints) return options.model_path;
  if (!options.flexible_model_path.empty()) return options.flexible_model_path;
  const std::string& p = options.model_path;
  if (p.size() > 4 && p.compare(p.size() - 4, 4, ".xml") == 0) return p.substr(0, p.size() - 4) + "_flexible.xml";
  return p + "_flexible.xml";
}

bool matchJointModel(ControllerOptions& controller, const PlantOptions& plant) {
  if (hasJointSprings(plant) || !controller.motor_angle_from_torque) return false;
  controller.motor_angle_from_torque = false;
  controller.flexible_joint_offset = false;
  return true;
}

}  // namespace compliant
