// ROS messages ↔ the core's types, with the checks that belong to the ROS side: joint names against the
// arm's, header stamps against the loop clock, message shapes and frames. Everything the trajectory layer
// validates itself (times increasing, finite values, URDF limits) is left to TrajectoryFollower::prepare(),
// whose reason is reported verbatim. Non-real-time.
#pragma once

#include <control_msgs/JointTolerance.h>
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

// FollowJointTrajectory tolerances → the follower's: a positive value sets the bound, 0 keeps the server's
// default (from `defaults`, follower order), −1 (any negative value) switches that check off.
Check toTolerances(const std::vector<control_msgs::JointTolerance>& in, const std::vector<std::string>& arm_joints,
                   const Eigen::VectorXd& default_position, const Eigen::VectorXd& default_velocity, const char* field,
                   std::vector<JointTolerance>& out);

// FollowJointTrajectoryGoal::goal_time_tolerance -> JointTrajectory::goal_time_tolerance [s], as the JTC's
// updateSegmentTolerances: > 0 sets it, 0 keeps the node's default (-1: "use the follower's"), < 0 means
// no grace time at all (0: a joint not within its goal tolerance at the last point's time aborts the goal).
double toGoalTimeTolerance(const ros::Duration& goal_time_tolerance);

// Checks a converted trajectory against the ROS-side limits (margin inside the position limits, tuned
// velocity limits). Unnamed joints are not checked.
Check checkLimits(const JointTrajectory& t, const std::vector<std::string>& arm_joints, const InputLimits& limits);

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
