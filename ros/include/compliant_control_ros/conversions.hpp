// ROS messages ↔ the core's types, with the checks a conversion needs: joint names against the arm's,
// message shapes and frames, a setpoint's limits. What else admits a trajectory or a goal (limits, header
// stamps, tolerances, the follower's own validation) is goal_admission's. Non-real-time.
#pragma once

#include <geometry_msgs/PoseStamped.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <trajectory_msgs/JointTrajectoryPoint.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "compliant/trajectory/joint_trajectory.hpp"
#include "compliant/trajectory/trajectory_follower.hpp"

namespace compliant::ros_bridge {

// Limits the ROS side enforces on incoming commands, on top of the URDF limits the follower checks.
// Tuned at runtime through dynamic_reconfigure. Vectors (n), the arm's joint order.
struct InputLimits {
  Eigen::VectorXd lower, upper;  // URDF position limits [rad]
  std::vector<bool> continuous;  // position limits do not apply
  Eigen::VectorXd max_velocity;  // [rad/s], ≤ the URDF's
  double position_margin = 0.0;  // [rad] keep commands this far inside [lower, upper]
};

// Outcome of a conversion: ok, or why not (and which FollowJointTrajectory error code it maps to).
struct Check {
  bool ok = true;
  std::string reason;
  enum Kind { kNone, kInvalidJoints, kInvalidGoal, kOldTimestamp } kind = kNone;
  explicit operator bool() const { return ok; }
  static Check fail(Kind k, std::string why) { return Check{false, std::move(why), k}; }
};

// msg → JointTrajectory for the arm with joints `arm_joints`. `start_time` [s, loop clock] is what the
// header stamp maps to (0 = now). Joint names: every name must be the arm's, no duplicates, and — unless
// `allow_partial` — every joint of the arm must be named. Points: time_from_start and the fields given.
Check toJointTrajectory(const trajectory_msgs::JointTrajectory& msg, const std::vector<std::string>& arm_joints,
                        double start_time, bool allow_partial, JointTrajectory& out);

// A streamed JointTrajectoryPoint (no joint names: n positions in the arm's joint order, optional n
// velocities) → StreamSetpoint (already sized n). Checks shape, finiteness, position and velocity limits,
// time_from_start ≥ 0.
Check toSetpoint(const trajectory_msgs::JointTrajectoryPoint& msg, const std::vector<std::string>& arm_joints,
                 const InputLimits& limits, StreamSetpoint& out);

// A PoseStamped → the tool pose in the arm's base frame. frame_id: empty or `base_frame` (taken as is), or
// `root_frame` (mapped with base_in_root⁻¹); anything else is refused (the node does not look up tf).
// The quaternion must be finite with a norm within 1e-3 of 1 (it is normalised).
Check toBasePose(const geometry_msgs::PoseStamped& msg, const std::string& base_frame, const std::string& root_frame,
                 const Eigen::Isometry3d& base_in_root, Eigen::Isometry3d& out);

// Comma-separated list for messages: "a, b, c".
std::string joinNames(const std::vector<std::string>& names);

// `text` with the non-ASCII symbols of the library's messages spelled in ASCII (≥ → ">=", ≤ → "<=",
// × → "x", ² → "^2", ...; anything else non-ASCII → '?'): /rosout and the console show only ASCII, while the
// library's reasons (and the action results, which keep them verbatim) may use the symbols.
std::string asciiText(const std::string& text);

}  // namespace compliant::ros_bridge
