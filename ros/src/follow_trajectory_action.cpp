#include "compliant_control_ros/follow_trajectory_action.hpp"

#include <ros/console.h>

namespace compliant::ros_bridge {

FollowTrajectoryAction::FollowTrajectoryAction(const ros::NodeHandle& nh, std::string arm_name, FollowTrajectoryArm arm)
    : name_(std::move(arm_name)), arm_(arm) {
  server_ = std::make_unique<ActionServer>(
      nh, "follow_joint_trajectory", [this](GoalHandle gh) { onGoal(gh); }, [this](GoalHandle gh) { onCancel(gh); },
      false);
}

void FollowTrajectoryAction::start() { server_->start(); }

void FollowTrajectoryAction::shutdown() {
  Result r;
  r.error_code = Result::INVALID_GOAL;
  r.error_string = "the controller shut down";
  if (goals_.pending.open) goals_.pending.handle.setRejected(r, r.error_string);
  if (goals_.active.open) goals_.active.handle.setAborted(r, r.error_string);
  goals_.pending.open = goals_.active.open = false;
}

void FollowTrajectoryAction::reject(GoalHandle& gh, int error_code, const std::string& text) {
  Result r;
  r.error_code = error_code;
  r.error_string = text;
  ROS_ERROR("[%s] follow_joint_trajectory goal rejected: %s", name_.c_str(), asciiText(text).c_str());
  gh.setRejected(r, text);
}

void FollowTrajectoryAction::onGoal(GoalHandle gh) {
  const GoalAdmission admitted = admitGoal(*gh.getGoal(), arm_.admission);
  if (!admitted) {
    reject(gh, admitted.error_code, admitted.error_string);
    return;
  }
  const JointTrajectory& traj = admitted.trajectory;
  if (traj.points.empty()) {  // JointTrajectoryController semantics: an empty goal stops the arm
    preempt("preempted by an empty goal (stop)");
    arm_.cartesian.stop("an empty goal");
    arm_.runtime.requestStop();
    gh.setAccepted();
    Result r;
    r.error_code = Result::SUCCESSFUL;
    r.error_string = "empty trajectory: stopping where the arm is";
    gh.setSucceeded(r, r.error_string);
    return;
  }
  arm_.cartesian.stop("a follow_joint_trajectory goal");
  std::uint64_t seq = 0;
  const Validation v = arm_.runtime.sendTrajectory(traj, &seq);
  if (!v) {  // every trajectory buffer in flight (admitGoal ran the follower's validation)
    reject(gh, Result::INVALID_GOAL, v.reason);
    return;
  }
  promotePending();  // the earlier goal's trajectory runs (at least until this one starts): it is accepted
  // Pending until the loop's verdict (onFeedback): the active goal is preempted only once this one is accepted.
  goals_.pending = GoalSlot{true, gh, seq, traj.points.size(), traj.points.back().time_from_start};
}

void FollowTrajectoryAction::onCommandSent(std::uint64_t seq) {
  goals_.last_command_seq = seq;
  promotePending();  // its trajectory runs until the command's starts; the command preempts it once accepted
}

void FollowTrajectoryAction::onCancel(GoalHandle gh) {
  if (goals_.active.open && gh == goals_.active.handle) {
    arm_.runtime.requestStop();
    Result r;
    r.error_code = Result::SUCCESSFUL;
    r.error_string = "canceled: stopping where the arm is";
    goals_.active.handle.setCanceled(r, r.error_string);
    goals_.active.open = false;
    ROS_INFO("[%s] follow_joint_trajectory goal canceled; stopping smoothly", name_.c_str());
  } else if (goals_.pending.open && gh == goals_.pending.handle) {
    arm_.runtime.requestStop();  // after the pending trajectory: it is stopped once the loop took it
    recallPending("canceled before the loop took it: stopping where the arm is");
  } else {
    gh.setCanceled();
  }
}

void FollowTrajectoryAction::recallPending(const std::string& text) {
  if (!goals_.pending.open) return;
  Result r;
  r.error_code = Result::SUCCESSFUL;
  r.error_string = text;
  goals_.pending.handle.setCanceled(r, text);  // a pending goal ends RECALLED
  goals_.pending.open = false;
  ROS_INFO("[%s] follow_joint_trajectory goal (trajectory %llu) %s", name_.c_str(),
           static_cast<unsigned long long>(goals_.pending.seq), text.c_str());
}

void FollowTrajectoryAction::preempt(const std::string& text) {
  recallPending(text);
  if (!goals_.active.open) return;
  Result r;
  r.error_code = Result::SUCCESSFUL;
  r.error_string = text;
  goals_.active.handle.setCanceled(r, text);
  goals_.active.open = false;
  ROS_INFO("[%s] follow_joint_trajectory goal %s", name_.c_str(), text.c_str());
}

void FollowTrajectoryAction::endGoal(int error_code, const std::string& text, bool succeeded) {
  if (!goals_.active.open) return;
  Result r;
  r.error_code = error_code;
  r.error_string = text;
  if (succeeded) {
    goals_.active.handle.setSucceeded(r, text);
    ROS_INFO("[%s] follow_joint_trajectory goal succeeded", name_.c_str());
  } else {
    goals_.active.handle.setAborted(r, text);
    ROS_WARN("[%s] follow_joint_trajectory goal aborted (error_code %d): %s", name_.c_str(), error_code,
             asciiText(text).c_str());
  }
  goals_.active.open = false;
}

void FollowTrajectoryAction::promotePending() {
  if (!goals_.pending.open) return;
  GoalSlot accepted = goals_.pending;
  goals_.pending.open = false;
  preempt("preempted by a newer goal");
  accepted.handle.setAccepted();
  goals_.active = accepted;
  ROS_INFO("[%s] follow_joint_trajectory goal accepted: %zu points over %.3f s (trajectory %llu)", name_.c_str(),
           accepted.points, accepted.duration, static_cast<unsigned long long>(accepted.seq));
}

void FollowTrajectoryAction::resolvePending(const ArmFeedback& fb, const std::string& rejection) {
  GoalSlot& p = goals_.pending;
  if (!p.open || fb.trajectory_seq < p.seq) return;  // the loop has not taken it yet
  // While a goal is pending no other trajectory is sent (a newer one recalls it first), so the loop's last
  // trajectory is this one and last_motion_status its verdict.
  if (fb.trajectory_seq == p.seq && isRejection(fb.last_motion_status)) {
    reject(p.handle,
           fb.last_motion_status == CommandStatus::kRejectedAllInPast ? Result::OLD_HEADER_TIMESTAMP
                                                                      : Result::INVALID_GOAL,
           std::string("refused by the control loop (") + toString(fb.last_motion_status) + ")" +
               (rejection.empty() ? "" : ": " + rejection));
    p.open = false;
    return;
  }
  GoalSlot accepted = p;
  p.open = false;
  preempt("preempted by a newer goal");
  accepted.handle.setAccepted();
  goals_.active = accepted;
  ROS_INFO("[%s] follow_joint_trajectory goal accepted: %zu points over %.3f s (trajectory %llu%s)", name_.c_str(),
           accepted.points, accepted.duration, static_cast<unsigned long long>(accepted.seq),
           fb.last_motion_status == CommandStatus::kQueued ? ", queued: starts at its header.stamp" : "");
}

void FollowTrajectoryAction::onFeedback(const ArmFeedback& fb, const std::string& rejection) {
  resolvePending(fb, rejection);
  const bool new_collision = fb.collisions > collisions_seen_;
  collisions_seen_ = fb.collisions;
  GoalSlot& a = goals_.active;
  if (!a.open) return;
  // The loop reports every trajectory's verdict under its own id (ArmFeedback::resultOf): this goal's, whether
  // its trajectory ran, waited queued behind another, or was discarded unrun by a stop, a newer command, a
  // collision or the running trajectory's path abort.
  const GoalResult r = fb.resultOf(a.seq);
  switch (r.state) {
    case GoalState::kSucceeded: endGoal(Result::SUCCESSFUL, "", true); return;
    case GoalState::kAborted: {
      if (r.fault == GoalFault::kStopped) {  // only a collision aborts with a stop: the arm did not follow the path
        endGoal(Result::PATH_TOLERANCE_VIOLATED, std::string(r.reason) + "; call reset_collision before the next goal",
                false);
        return;
      }
      const bool path = r.fault == GoalFault::kPathPosition || r.fault == GoalFault::kPathVelocity;
      const bool goal = r.fault == GoalFault::kGoalTolerance || r.fault == GoalFault::kGoalTimeExceeded;
      endGoal(path   ? Result::PATH_TOLERANCE_VIOLATED
              : goal ? Result::GOAL_TOLERANCE_VIOLATED
                     : Result::INVALID_GOAL,
              r.reason, false);
      return;
    }
    case GoalState::kPreempted:
      preempt(std::string("preempted in the loop") + (r.reason[0] ? ": " : "") + r.reason);
      return;
    case GoalState::kActive:
    case GoalState::kIdle: break;
  }
  // A collision whose reaction took the arm ends the active goal whatever it was waiting for; the loop reports
  // the aborts of the running and the queued trajectory, this covers a goal it does not know (yet).
  if (new_collision && fb.collision_reacting) {
    endGoal(Result::PATH_TOLERANCE_VIOLATED,
            std::string("aborted: a collision stopped the arm (") + toString(fb.collision_event.kind) + ", magnitude " +
                std::to_string(fb.collision_event.magnitude) + " > threshold " +
                std::to_string(fb.collision_event.threshold) + "); call reset_collision before the next goal",
            false);
    return;
  }
  if (r.state == GoalState::kIdle) {
    // Not known to the follower: not taken yet, or taken and superseded in the same cycle by a newer command.
    if (fb.trajectory_seq > a.seq && fb.trajectory_seq == goals_.last_command_seq &&
        fb.setpoint_seq < fb.trajectory_seq && !isRejection(fb.last_motion_status)) {
      preempt("preempted by a trajectory on the command topic");
      return;
    }
    if (fb.goal.trajectory_id > a.seq) {
      preempt("replaced by a newer trajectory");
      return;
    }
    if (fb.stop_seq > a.seq) {
      preempt("preempted by a stop");
      return;
    }
  }

  control_msgs::FollowJointTrajectoryFeedback f;
  if (!arm_.state.fillFeedback(f)) return;
  a.handle.publishFeedback(f);
}

}  // namespace compliant::ros_bridge
