// FollowTrajectoryAction: the control_msgs/FollowJointTrajectory action server of one arm
// (<arm ns>/compliant_controller/follow_joint_trajectory), with JointTrajectoryController semantics:
//
//   goal      admitted by admitGoal() (goal_admission.hpp: joint names, stamp, limits, tolerances, the
//             follower's validation; a trajectory with nothing left to execute); refused -> rejected with
//             its INVALID_JOINTS / OLD_HEADER_TIMESTAMP / INVALID_GOAL, and the active goal carries on. An
//             empty trajectory with joint names stops the arm and succeeds at once. Otherwise Cartesian
//             control ends, the trajectory goes to ArmRuntime and the goal waits (pending) for the loop's
//             verdict: accepted (or queued) by the follower -> the active goal (if any) is preempted and
//             this one becomes active; refused -> rejected, the active goal carries on. Validate, then preempt.
//   cancel    of the active goal: the arm stops smoothly, the goal ends canceled; of the pending goal: it
//             ends canceled (recalled) and its trajectory is stopped as soon as the loop took it.
//   feedback  onFeedback(), from the monitor timer: the loop's verdict on the pending goal, and on the
//             active goal's trajectory (succeeded, aborted by a tolerance, preempted, refused by the
//             follower, replaced by a newer accepted trajectory or a stop) ends the goal with the matching
//             error code; else the latest snapshot goes out as action feedback. A path-tolerance abort of
//             the running trajectory also aborts the goal whose trajectory was queued behind it
//             (PATH_TOLERANCE_VIOLATED, as the JTC): every accepted goal ends. So does the active goal when
//             a collision's reaction (stop, float) takes the arm: aborted, PATH_TOLERANCE_VIOLATED, the
//             reason naming the event (ArmRuntime aborts the running trajectory's goal; a queued one is
//             discarded with the stop and ended here).
//   preempt() another input (setpoint, target_pose, an empty goal) took the arm: the open goals end.
//
// Threads: everything, callbacks included, runs on the arm's thread (ArmInterface's callback queue).
#pragma once

#include <actionlib/server/action_server.h>
#include <control_msgs/FollowJointTrajectoryAction.h>
#include <ros/node_handle.h>

#include <cstdint>
#include <memory>
#include <string>

#include "compliant/runtime/arm_runtime.hpp"
#include "compliant_control_ros/cartesian_input.hpp"
#include "compliant_control_ros/goal_admission.hpp"
#include "compliant_control_ros/state_publisher.hpp"

namespace compliant::ros_bridge {

// The arm the action serves: its objects, which all outlive the action and are used on the arm thread.
struct FollowTrajectoryArm {
  ArmRuntime& runtime;                // goals' trajectories and stops go here; its feedback ends them
  const AdmissionContext& admission;  // what a goal is admitted against (admitGoal)
  CartesianInput& cartesian;          // ended before a goal moves (or stops) the arm
  const ArmStatePublisher& state;     // the latest snapshot, for action feedback
};

class FollowTrajectoryAction {
 public:
  // Advertises the action under `nh` (not yet served: call start()).
  FollowTrajectoryAction(const ros::NodeHandle& nh, std::string arm_name, FollowTrajectoryArm arm);
  FollowTrajectoryAction(const FollowTrajectoryAction&) = delete;
  FollowTrajectoryAction& operator=(const FollowTrajectoryAction&) = delete;

  void start();
  // Aborts the active goal (the controller shut down). Call once the arm thread has stopped.
  void shutdown();

  bool hasGoal() const { return goals_.active.open; }
  // Another input (or the loop) took the arm: cancels the active goal and recalls the pending one (if
  // any), reporting `text`.
  void preempt(const std::string& text);
  // A trajectory from the command topic went to the loop as `seq`: a
  // pending goal is accepted; the active goal ends once the loop accepts the command (onFeedback).
  void onCommandSent(std::uint64_t seq);
  // The loop's latest feedback and the follower's last refusal reason: ends the active goal when its
  // trajectory is over, else publishes action feedback.
  void onFeedback(const ArmFeedback& feedback, const std::string& rejection);

 private:
  using ActionServer = actionlib::ActionServer<control_msgs::FollowJointTrajectoryAction>;
  using GoalHandle = ActionServer::GoalHandle;
  using Result = control_msgs::FollowJointTrajectoryResult;

  void onGoal(GoalHandle gh);
  void onCancel(GoalHandle gh);
  void reject(GoalHandle& gh, int error_code, const std::string& text);
  // Ends the active goal (no-op without one).
  void endGoal(int error_code, const std::string& text, bool succeeded);
  // The loop's verdict on the pending goal's trajectory, once the feedback has it.
  void resolvePending(const ArmFeedback& fb, const std::string& rejection);
  void recallPending(const std::string& text);
  // A newer trajectory is about to be sent while a goal is pending: that goal is accepted now (its
  // trajectory runs at least until the newer one starts; the newer one preempts it once accepted).
  void promotePending();

  std::string name_;  // the arm, for log lines
  FollowTrajectoryArm arm_;
  std::uint64_t collisions_seen_ = 0;  // ArmFeedback::collisions at the last onFeedback
  std::unique_ptr<ActionServer> server_;

  // Every piece of goal state. A goal is pending from onGoal until the loop's verdict on its trajectory
  // (a few ms: onFeedback), then active or rejected. At most one of each: a newer goal or command
  // accepts the pending one first (promotePending).
  struct GoalSlot {
    bool open = false;
    GoalHandle handle;      // valid while open
    std::uint64_t seq = 0;  // ArmRuntime's sequence number of the goal's trajectory
    std::size_t points = 0;
    double duration = 0.0;  // [s] time_from_start of the last point
  };
  struct Goals {
    GoalSlot active;                     // accepted: its trajectory runs (or is queued) in the follower
    GoalSlot pending;                    // sent to the loop, not yet accepted
    std::uint64_t last_command_seq = 0;  // the command topic's latest trajectory
  } goals_;
};

}  // namespace compliant::ros_bridge
