// FollowTrajectoryAction: the control_msgs/FollowJointTrajectory action server of one arm
// (<arm ns>/compliant_controller/follow_joint_trajectory), with JointTrajectoryController semantics:
//
//   goal      converted and checked (joint names, stamp, limits, tolerances); refused → rejected with
//             INVALID_JOINTS / OLD_HEADER_TIMESTAMP / INVALID_GOAL. An empty trajectory stops the arm and
//             succeeds at once. Otherwise sent to ArmRuntime; once the runtime took it, the active goal (if
//             any) is canceled and the new one becomes active.
//   cancel    of the active goal: the arm stops smoothly, the goal ends canceled.
//   feedback  onFeedback(), from the monitor timer: the loop's verdict on the active goal's trajectory
//             (succeeded, aborted by a tolerance, preempted, refused by the follower, replaced) ends the
//             goal with the matching error code; else the latest snapshot goes out as action feedback.
//   preempt() another input (command topic, setpoint, target_pose) took the arm: the active goal ends.
//
// Threads: everything, callbacks included, runs on the arm's thread (ArmInterface's callback queue).
#pragma once

#include <actionlib/server/action_server.h>
#include <control_msgs/FollowJointTrajectoryAction.h>
#include <ros/node_handle.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "compliant/runtime/arm_runtime.hpp"
#include "compliant_control_ros/conversions.hpp"

namespace compliant::ros_bridge {

// What the action server asks of the arm it serves (all called on the arm thread).
struct FollowTrajectoryHooks {
  // Converts and checks a goal's trajectory (joint names, header stamp, limits), as the command topic does.
  std::function<Check(const trajectory_msgs::JointTrajectory& msg, JointTrajectory& out)> prepare;
  // A goal is about to move (or stop) the arm: end whatever other input drives it (Cartesian control).
  std::function<void(const char* why)> before_motion;
  // Action feedback from the latest snapshot; false when there is none yet.
  std::function<bool(control_msgs::FollowJointTrajectoryFeedback& feedback)> fill_feedback;
};

class FollowTrajectoryAction {
 public:
  // Advertises the action under `nh` (not yet served: call start()). `default_tolerances` are the
  // follower's, used where a goal leaves a tolerance at 0.
  FollowTrajectoryAction(const ros::NodeHandle& nh, std::string arm_name, std::vector<std::string> joints,
                         ArmRuntime& runtime, Tolerances default_tolerances, FollowTrajectoryHooks hooks);
  FollowTrajectoryAction(const FollowTrajectoryAction&) = delete;
  FollowTrajectoryAction& operator=(const FollowTrajectoryAction&) = delete;

  void start();
  // Aborts the active goal (the controller shut down). Call once the arm thread has stopped.
  void shutdown();

  bool hasGoal() const { return goal_.active; }
  // Another input (or the loop) took the arm: cancels the active goal (if any), reporting `text`.
  void preempt(const std::string& text);
  // The loop's latest feedback and the follower's last refusal reason: ends the active goal when its
  // trajectory is over, else publishes action feedback.
  void onFeedback(const ArmFeedback& feedback, const std::string& rejection);

 private:
  using ActionServer = actionlib::ActionServer<control_msgs::FollowJointTrajectoryAction>;
  using GoalHandle = ActionServer::GoalHandle;
  using Result = control_msgs::FollowJointTrajectoryResult;

  void onGoal(GoalHandle gh);
  void onCancel(GoalHandle gh);
  // Goal → follower trajectory with its tolerances; fails with the reason the goal is rejected for.
  Check prepareGoal(const control_msgs::FollowJointTrajectoryGoal& goal, JointTrajectory& out) const;
  // Ends the active goal (no-op without one).
  void endGoal(int error_code, const std::string& text, bool succeeded);

  std::string name_;  // the arm, for log lines
  std::vector<std::string> joints_;
  ArmRuntime* runtime_;
  Tolerances default_tolerances_;
  FollowTrajectoryHooks hooks_;
  std::unique_ptr<ActionServer> server_;

  // Every piece of goal state. Goals are accepted or rejected within onGoal, so none waits between the
  // two: at most one goal is open, the active one.
  struct ActiveGoal {
    bool active = false;
    GoalHandle handle;      // valid while active
    std::uint64_t seq = 0;  // ArmRuntime's sequence number of the goal's trajectory
  } goal_;
};

}  // namespace compliant::ros_bridge
