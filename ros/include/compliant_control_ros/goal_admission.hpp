// Admission: every check a trajectory (the command topic) or a FollowJointTrajectory goal passes on the ROS
// side, in one place and in one order, before anything reaches the loop or preempts what runs there — as the
// JointTrajectoryController's goalCB admits a goal in one function. Validate, then preempt.
//
//   admitGoal(goal, arm)            the action's goal → the follower's trajectory with its tolerances, or
//                                   the control_msgs error code and text it is rejected with:
//     trajectory.joint_names empty                              INVALID_JOINTS
//     admitTrajectory() below                                   its Check's kind
//     path_tolerance / goal_tolerance: unknown joint            INVALID_JOINTS; not finite: INVALID_GOAL
//     the follower's validation (times increasing, sizes,       INVALID_GOAL
//       URDF limits, segment limits, capacity)
//   admitTrajectory(msg, arm, out)  the checks a trajectory on the command topic passes too:
//     joint names (unknown, duplicate, missing)                 kInvalidJoints (toJointTrajectory)
//     the arm held by its collision reaction (with points)      kInvalidGoal
//     the ROS-side limits (margin, tuned velocity limits)       kInvalidGoal (checkLimits)
//     nothing left to execute: header.stamp 0 and the last      kInvalidGoal
//       point at time_from_start 0; an old header.stamp         kOldTimestamp
//
// An empty trajectory that names the joints is admitted: it stops the arm (JTC semantics). What only the loop
// knows — the join from the current desired state to the first point — is decided there
// (CommandStatus::kRejectedLimits, reported through the feedback). Non-real-time: the arm's thread.
#pragma once

#include <control_msgs/FollowJointTrajectoryAction.h>
#include <control_msgs/JointTolerance.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "compliant/trajectory/follower_config.hpp"
#include "compliant/trajectory/joint_trajectory.hpp"
#include "compliant_control_ros/conversions.hpp"
#include "compliant_control_ros/loop_clock.hpp"

namespace compliant::ros_bridge {

// What a trajectory is admitted against, at the time it arrives: references to the arm's own objects
// (ArmInterface's), read on the arm thread; none is copied, so a tuned limit applies to the next goal.
struct AdmissionContext {
  const FollowerConfig& follower;  // a checkedConfig(): the joints (order), URDF limits, capacity, default tolerances
  const InputLimits& limits;       // the ROS side's, tuned by dynamic_reconfigure
  bool allow_partial_joints;       // ~allow_partial_joints_goal: a trajectory may leave joints out
  const LoopClock& clock;          // header.stamp → loop time, and the loop's "now"
  const std::string& held;         // why the arm takes no motion now (its collision reaction holds it); "" = free
};

// The verdict on a goal: admitted (error_code SUCCESSFUL, `trajectory` ready for ArmRuntime::sendTrajectory,
// its tolerances and goal time tolerance filled in), or rejected with `error_code` and `error_string`.
struct GoalAdmission {
  int error_code = control_msgs::FollowJointTrajectoryResult::SUCCESSFUL;
  std::string error_string;    // the rejection's reason (non-ASCII symbols possible: asciiText for logs)
  JointTrajectory trajectory;  // admitted only; no points = stop the arm
  explicit operator bool() const { return error_code == control_msgs::FollowJointTrajectoryResult::SUCCESSFUL; }
};

GoalAdmission admitGoal(const control_msgs::FollowJointTrajectoryGoal& goal, const AdmissionContext& arm);

// The part of admitGoal that the command topic shares: msg → `out` (start_time from header.stamp on the loop
// clock, 0 = now), or the reason it is refused. The follower validates it when it is sent.
Check admitTrajectory(const trajectory_msgs::JointTrajectory& msg, const AdmissionContext& arm, JointTrajectory& out);

// Checks a converted trajectory against the ROS-side limits (margin inside the position limits, tuned
// velocity limits, the velocity implied between points). Unnamed joints are not checked.
Check checkLimits(const JointTrajectory& t, const std::vector<std::string>& arm_joints, const InputLimits& limits);

// FollowJointTrajectory tolerances → the follower's: a positive value sets the bound, 0 keeps the server's
// default (from `defaults`, follower order), −1 (any negative value) switches that check off.
Check toTolerances(const std::vector<control_msgs::JointTolerance>& in, const std::vector<std::string>& arm_joints,
                   const Eigen::VectorXd& default_position, const Eigen::VectorXd& default_velocity, const char* field,
                   std::vector<JointTolerance>& out);

// FollowJointTrajectoryGoal::goal_time_tolerance -> JointTrajectory::goal_time_tolerance [s], as the JTC's
// updateSegmentTolerances: > 0 sets it, 0 keeps the node's default (-1: "use the follower's"), < 0 means
// no grace time at all (0: a joint not within its goal tolerance at the last point's time aborts the goal).
double toGoalTimeTolerance(const ros::Duration& goal_time_tolerance);

}  // namespace compliant::ros_bridge
