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

enum class SegmentLimitPolicy { kUnchecked, kReject, kTimeScale };

struct FollowerConfig {
  std::vector<std::string> joint_names;  // (n) unique
  Eigen::VectorXd lower_limits;          // (n) [rad or m]; ignored for continuous joints
  Eigen::VectorXd upper_limits;          // (n) [rad or m]; ignored for continuous joints
  // Velocity and acceleration limits. prepareTrajectory refuses a trajectory whose segments imply more
  // (or time-scales it, see scale_to_limits); streaming and stops plan within them. followerConfigFor()
  // takes max_velocity from the URDF and max_acceleration = 10 rad/s² on every joint: the Kortex MoveIt
  // figure for J5-J7 (gen3_parameters.md §1.2, which gives 1 rad/s² for J1-J4, a planning figure far
  // below what the actuators do).
  Eigen::VectorXd max_velocity;      // (n) [rad/s or m/s] > 0: input check, streaming durations
  Eigen::VectorXd max_acceleration;  // (n) [rad/s² or m/s²] > 0: input check, stop and streaming durations
  std::vector<bool> continuous;      // (n) or empty (= none continuous)
  std::size_t max_points = 100;      // capacity of a trajectory, ≥ 1
  // What prepareTrajectory does with a trajectory whose segments imply a velocity or an acceleration
  // beyond max_velocity / max_acceleration: kReject refuses it naming the joint, the segment and the
  // figure (INVALID_GOAL, what a user of the JointTrajectoryController expects of an infeasible goal);
  // kTimeScale slows the whole trajectory down uniformly (every time_from_start × s, velocities / s,
  // accelerations / s², the smallest s ≥ 1 that fits), as MoveIt's time parameterisation would have.
  // kUnchecked (the struct's default, for the unit tests' synthetic configurations) checks only the given
  // velocities; a robot's configuration sets kReject (followerConfigFor should). Positions beyond the
  // position limits are refused under every policy.
  SegmentLimitPolicy segment_limits = SegmentLimitPolicy::kUnchecked;

  // [s] shortest smooth stop; a quarter of it is how long a stop's deceleration takes to ramp to
  // max_acceleration (the stops' jerk: max_acceleration / (stop_min_duration / 4), planStopToRest).
  double stop_min_duration = 0.05;
  double stream_min_horizon = 0.01;  // [s] shortest replan horizon of a streamed setpoint
  double stream_timeout = 0.1;       // [s] watchdog: no setpoint for longer than this → stop, stale flag

  Tolerances default_tolerances;  // sizes (n) or empty (= 0, unchecked); goal_time [s] ≥ 0
};

}  // namespace compliant
