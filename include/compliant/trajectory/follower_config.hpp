// Configuration of a TrajectoryFollower: the joints it drives, their limits, the smooth-stop and
// streaming timings, and the default tolerances. Checked once, at construction (checkedConfig()).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "compliant/core/error.hpp"
#include "compliant/trajectory/tolerances.hpp"

namespace compliant {

// Thrown on set-up errors (a FollowerConfig that does not make sense). Never thrown by the RT functions.
class TrajectoryError : public Error {
 public:
  using Error::Error;
};

struct FollowerConfig {
  std::vector<std::string> joint_names;  // (n) unique
  Eigen::VectorXd lower_limits;          // (n) [rad or m]; ignored for continuous joints
  Eigen::VectorXd upper_limits;          // (n) [rad or m]; ignored for continuous joints
  Eigen::VectorXd max_velocity;          // (n) [rad/s or m/s] > 0: input check, streaming durations
  Eigen::VectorXd max_acceleration;      // (n) [rad/s² or m/s²] > 0: stop and streaming durations
  std::vector<bool> continuous;          // (n) or empty (= none continuous)
  std::size_t max_points = 100;          // capacity of a trajectory, ≥ 1

  double stop_min_duration = 0.05;   // [s] shortest smooth stop (bounds the jerk of a stop from rest)
  double stream_min_horizon = 0.01;  // [s] shortest replan horizon of a streamed setpoint
  double stream_timeout = 0.1;       // [s] watchdog: no setpoint for longer than this → stop, stale flag

  Tolerances default_tolerances;  // sizes (n) or empty (= 0, unchecked); goal_time [s] ≥ 0
};

}  // namespace compliant
