#include "compliant/control/controller_options.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "compliant/core/error.hpp"

namespace compliant {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void requireSize(const Eigen::VectorXd& v, Eigen::Index n, const std::string& name) {
  if (v.size() != n) {
    throw InvalidArgument(name + ": expected " + std::to_string(n) + " entries (one per joint), got " +
                          std::to_string(v.size()));
  }
}

void requirePositive(const Eigen::VectorXd& v, const std::string& name, bool allow_zero = false) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!(allow_zero ? v[i] >= 0.0 : v[i] > 0.0)) {  // also rejects NaN
      throw InvalidArgument(name + "[" + std::to_string(i) + "]: expected a " +
                            (allow_zero ? "non-negative" : "positive") + " value, got " + std::to_string(v[i]));
    }
  }
}

void fillDefault(Eigen::VectorXd& v, Eigen::Index n, double value) {
  if (v.size() == 0) v = Eigen::VectorXd::Constant(n, value);
}

void completeCollision(CollisionOptions& c, const Eigen::VectorXd& torque_limit, Eigen::Index n) {
  fillDefault(c.observer_gain, n, 50.0);
  requireSize(c.observer_gain, n, "collision.observer_gain");
  requirePositive(c.observer_gain, "collision.observer_gain");
  if (!c.observer_gain.allFinite()) throw InvalidArgument("collision.observer_gain: expected finite values");
  if (!(c.wrench_damping >= 0.0 && std::isfinite(c.wrench_damping)))
    throw InvalidArgument("collision.wrench_damping: expected a finite value >= 0, got " +
                          std::to_string(c.wrench_damping));
  if (c.stop_stiffness.size() == 0) c.stop_stiffness = 2.5 * torque_limit;
  if (c.stop_damping.size() == 0) c.stop_damping = 0.5 * torque_limit;
  if (c.float_damping.size() == 0) c.float_damping = 0.1 * torque_limit;
  for (const auto& [v, name] : {std::pair<const Eigen::VectorXd*, const char*>{&c.stop_stiffness, "stop_stiffness"},
                                {&c.stop_damping, "stop_damping"},
                                {&c.float_damping, "float_damping"}}) {
    requireSize(*v, n, std::string("collision.") + name);
    requirePositive(*v, std::string("collision.") + name, true);
    if (!v->allFinite()) throw InvalidArgument(std::string("collision.") + name + ": expected finite values");
  }
  if (!(c.retract_distance >= 0.0 && c.retract_distance <= 0.2))
    throw InvalidArgument("collision.retract_distance: expected 0..0.2 m, got " + std::to_string(c.retract_distance));
  if (!(c.retract_time > 0.0 && std::isfinite(c.retract_time)))
    throw InvalidArgument("collision.retract_time: expected a finite time > 0");
  // The thresholds' sizes and signs are checked by CollisionDetector's constructor (InvalidArgument).
}

void requirePositive(double v, const char* name) {
  if (!(v > 0.0)) throw InvalidArgument(std::string(name) + ": expected > 0 (inf = off), got " + std::to_string(v));
}

void completeLimits(const PowerForceLimits& l) {
  requirePositive(l.task_force_limit, "limits.task_force_limit");
  requirePositive(l.task_torque_limit, "limits.task_torque_limit");
  requirePositive(l.tool_speed_limit, "limits.tool_speed_limit");
  requirePositive(l.energy_tank_capacity, "limits.energy_tank_capacity");
  if (!(l.tool_speed_damping > 0.0 && std::isfinite(l.tool_speed_damping)))
    throw InvalidArgument("limits.tool_speed_damping: expected a finite value > 0");
}

void completeDampingDesign(DampingDesignOptions& d, Eigen::Index n) {
  fillDefault(d.joint_ratio, n, 0.8);
  requireSize(d.joint_ratio, n, "damping_design.joint_ratio");
  requirePositive(d.joint_ratio, "damping_design.joint_ratio", true);
  if (!d.joint_ratio.allFinite() || !d.task_ratio.allFinite() || (d.task_ratio.array() < 0.0).any())
    throw InvalidArgument("damping_design: ratios must be finite and >= 0");
  if (!(d.update_period >= 0.0 && std::isfinite(d.update_period)))
    throw InvalidArgument("damping_design.update_period: expected a finite period >= 0");
  if (!(d.inverse_inertia_regularization > 0.0 && std::isfinite(d.inverse_inertia_regularization)))
    throw InvalidArgument("damping_design.inverse_inertia_regularization: expected a finite value > 0");
}

}  // namespace

ControllerOptions completeOptions(ControllerOptions o, const RobotModel& model) {
  const auto n = static_cast<Eigen::Index>(model.dof());
  requireSize(o.rotor_inertia, n, "rotor_inertia");
  requirePositive(o.rotor_inertia, "rotor_inertia");
  if (o.torque_limit.size() == 0) o.torque_limit = model.effortLimits();
  requireSize(o.torque_limit, n, "torque_limit");
  requirePositive(o.torque_limit, "torque_limit");
  fillDefault(o.max_joint_damping_torque, n, kInf);
  requireSize(o.max_joint_damping_torque, n, "max_joint_damping_torque");
  requirePositive(o.max_joint_damping_torque, "max_joint_damping_torque");
  if (o.velocity_limit.size() == 0) o.velocity_limit = model.velocityLimits();
  requireSize(o.velocity_limit, n, "velocity_limit");
  requirePositive(o.velocity_limit, "velocity_limit", true);
  if (o.velocity_limit_damping.size() == 0) {
    o.velocity_limit_damping = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double v = o.velocity_limit[i];
      if (v > 0.0 && std::isfinite(v)) o.velocity_limit_damping[i] = o.torque_limit[i] / v;
    }
  }
  requireSize(o.velocity_limit_damping, n, "velocity_limit_damping");
  requirePositive(o.velocity_limit_damping, "velocity_limit_damping", true);
  if (!(o.velocity_limit_onset > 0.0 && o.velocity_limit_onset < 1.0))
    throw InvalidArgument("velocity_limit_onset: expected a fraction in (0, 1), got " +
                          std::to_string(o.velocity_limit_onset));
  if (!(o.velocity_hard_limit_ratio >= 1.0))
    throw InvalidArgument("velocity_hard_limit_ratio: expected >= 1, got " +
                          std::to_string(o.velocity_hard_limit_ratio));
  fillDefault(o.fault_damping, n, 2.0);
  requireSize(o.fault_damping, n, "fault_damping");
  requirePositive(o.fault_damping, "fault_damping", true);
  if (o.flexible_joint_offset || o.motor_angle_from_torque) {
    requireSize(o.joint_stiffness, n, "joint_stiffness");
    requirePositive(o.joint_stiffness, "joint_stiffness");
  }
  if (!(o.motor_velocity_filter_hz >= 0.0))
    throw InvalidArgument("motor_velocity_filter_hz: expected >= 0 (inf: unfiltered)");
  if (o.torque_sensor_sign != 1.0 && o.torque_sensor_sign != -1.0) {
    throw InvalidArgument("torque_sensor_sign: expected +1 or -1, got " + std::to_string(o.torque_sensor_sign));
  }
  if (!(o.torque_rate_limit > 0.0)) throw InvalidArgument("torque_rate_limit: expected > 0");
  if (!(o.nominal_period > 0.0 && std::isfinite(o.nominal_period))) {
    throw InvalidArgument("nominal_period: expected a positive period in seconds");
  }
  if (!(o.max_period >= o.nominal_period)) throw InvalidArgument("max_period: expected >= nominal_period");
  if (!(o.observer_window >= 0.0 && o.observer_window <= 60.0)) {
    throw InvalidArgument("observer_window: expected 0..60 s");
  }
  if (!(o.observer_integral_clamp >= 0.0)) throw InvalidArgument("observer_integral_clamp: expected >= 0");
  if (!(o.null_space_regularization > 0.0)) throw InvalidArgument("null_space_regularization: expected > 0");
  if (!(o.ramp_time >= 0.0 && std::isfinite(o.ramp_time))) throw InvalidArgument("ramp_time: expected >= 0");
  if (!(o.min_damping_ratio >= 0.0 && o.min_damping_ratio <= 10.0))
    throw InvalidArgument("min_damping_ratio: expected 0..10, got " + std::to_string(o.min_damping_ratio));
  if (!(o.max_stiffening_power > 0.0))
    throw InvalidArgument("max_stiffening_power: expected > 0 (inf = off), got " +
                          std::to_string(o.max_stiffening_power));
  for (int i = 0; i < 6; ++i) {
    if (!(o.max_task_damping_wrench[i] > 0.0)) throw InvalidArgument("max_task_damping_wrench: expected > 0");
  }
  if (o.collision.enabled) completeCollision(o.collision, o.torque_limit, n);
  completeLimits(o.limits);
  completeDampingDesign(o.damping_design, n);
  return o;
}

bool validGains(const GainSet& g) { return checkGains(g, g.dof()).ok; }

const GainSet& checkedGains(const GainSet& g, const RobotModel& model) {
  const GainCheck check = checkGains(g, static_cast<Eigen::Index>(model.dof()));
  if (!check) throw InvalidArgument(std::string("gains: ") + check.reason);
  return g;
}

}  // namespace compliant
