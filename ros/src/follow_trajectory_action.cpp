#include "compliant_control_ros/follow_trajectory_action.hpp"

#include <ros/console.h>

namespace compliant::ros_bridge {

namespace {

bool isRejection(CommandStatus s) {
  return s == CommandStatus::kRejectedNotValidated || s == CommandStatus::kRejectedShape ||
         s == CommandStatus::kRejectedAllInPast || s == CommandStatus::kRejectedInvalid;
}

}  // namespace

FollowTrajectoryAction::FollowTrajectoryAction(const ros::NodeHandle& nh, std::string arm_name,
                                               std::vector<std::string> joints, ArmRuntime& runtime,
                                               Tolerances default_tolerances, FollowTrajectoryHooks hooks)
    : name_(std::move(arm_name)),
      joints_(std::move(joints)),
      runtime_(&runtime),
      default_tolerances_(std::move(default_tolerances)),
      hooks_(std::move(hooks)) {
  server_ = std::make_unique<ActionServer>(
      nh, "follow_joint_trajectory", [this](GoalHandle gh) { onGoal(gh); }, [this](GoalHandle gh) { onCancel(gh); },
      false);
}

void FollowTrajectoryAction::start() { server_->start(); }

void FollowTrajectoryAction::shutdown() {
  if (!goal_.active) return;
  Result r;
  r.error_code = Result::INVALID_GOAL;
  r.error_string = "the controller shut down";
  goal_.handle.setAborted(r, r.error_string);
  goal_.active = false;
}

Check FollowTrajectoryAction::prepareGoal(const control_msgs::FollowJointTrajectoryGoal& goal,
                                          JointTrajectory& out) const {
  Check c = hooks_.prepare(goal.trajectory, out);
  if (!c) return c;
  const Eigen::VectorXd none;
  const Tolerances& d = default_tolerances_;
  c = toTolerances(goal.path_tolerance, joints_, d.path_position.size() ? d.path_position : none,
                   d.path_velocity.size() ? d.path_velocity : none, "path_tolerance", out.path_tolerance);
  if (c)
    c = toTolerances(goal.goal_tolerance, joints_, d.goal_position.size() ? d.goal_position : none,
                     d.goal_velocity.size() ? d.goal_velocity : none, "goal_tolerance", out.goal_tolerance);
  const double gtt = goal.goal_time_tolerance.toSec();
  out.goal_time_tolerance = gtt > 0.0 ? gtt : -1.0;
  return c;
}

void FollowTrajectoryAction::onGoal(GoalHandle gh) {
  Result r;
  auto reject = [&](int code, const std::string& why) {
    r.error_code = code;
    r.error_string = why;
    ROS_ERROR("[%s] follow_joint_trajectory goal rejected: %s", name_.c_str(), why.c_str());
    gh.setRejected(r, why);
  };
  JointTrajectory traj;
  const Check c = prepareGoal(*gh.getGoal(), traj);
  if (!c) {
    reject(c.kind == Check::kInvalidJoints  ? Result::INVALID_JOINTS
           : c.kind == Check::kOldTimestamp ? Result::OLD_HEADER_TIMESTAMP
                                            : Result::INVALID_GOAL,
           c.reason);
    return;
  }
  if (traj.points.empty()) {  // JointTrajectoryController semantics: an empty goal stops the arm
    preempt("preempted by an empty goal (stop)");
    hooks_.before_motion("an empty goal");
    runtime_->requestStop();
    gh.setAccepted();
    r.error_code = Result::SUCCESSFUL;
    r.error_string = "empty trajectory: stopping where the arm is";
    gh.setSucceeded(r, r.error_string);
    return;
  }
  hooks_.before_motion("a follow_joint_trajectory goal");
  std::uint64_t seq = 0;
  const Validation v = runtime_->sendTrajectory(traj, &seq);
  if (!v) {
    reject(Result::INVALID_GOAL, v.reason);
    return;
  }
  preempt("preempted by a newer goal");
  gh.setAccepted();
  goal_.handle = gh;
  goal_.seq = seq;
  goal_.active = true;
  ROS_INFO("[%s] follow_joint_trajectory goal accepted: %zu points over %.3f s (trajectory %llu)", name_.c_str(),
           traj.points.size(), traj.points.back().time_from_start, static_cast<unsigned long long>(seq));
}

void FollowTrajectoryAction::onCancel(GoalHandle gh) {
  if (goal_.active && gh == goal_.handle) {
    runtime_->requestStop();
    Result r;
    r.error_code = Result::SUCCESSFUL;
    r.error_string = "canceled: stopping where the arm is";
    goal_.handle.setCanceled(r, r.error_string);
    goal_.active = false;
    ROS_INFO("[%s] follow_joint_trajectory goal canceled; stopping smoothly", name_.c_str());
  } else {
    gh.setCanceled();
  }
}

void FollowTrajectoryAction::preempt(const std::string& text) {
  if (!goal_.active) return;
  Result r;
  r.error_code = Result::SUCCESSFUL;
  r.error_string = text;
  goal_.handle.setCanceled(r, text);
  goal_.active = false;
  ROS_INFO("[%s] follow_joint_trajectory goal %s", name_.c_str(), text.c_str());
}

void FollowTrajectoryAction::endGoal(int error_code, const std::string& text, bool succeeded) {
  if (!goal_.active) return;
  Result r;
  r.error_code = error_code;
  r.error_string = text;
  if (succeeded) {
    goal_.handle.setSucceeded(r, text);
    ROS_INFO("[%s] follow_joint_trajectory goal succeeded", name_.c_str());
  } else {
    goal_.handle.setAborted(r, text);
    ROS_WARN("[%s] follow_joint_trajectory goal aborted (error_code %d): %s", name_.c_str(), error_code, text.c_str());
  }
  goal_.active = false;
}

void FollowTrajectoryAction::onFeedback(const ArmFeedback& fb, const std::string& rejection) {
  if (!goal_.active) return;
  if (fb.goal.trajectory_id == goal_.seq) {
    switch (fb.goal.state) {
      case GoalState::kSucceeded: endGoal(Result::SUCCESSFUL, "", true); return;
      case GoalState::kAborted: {
        const bool path = fb.goal.fault == GoalFault::kPathPosition || fb.goal.fault == GoalFault::kPathVelocity;
        const bool goal = fb.goal.fault == GoalFault::kGoalTolerance || fb.goal.fault == GoalFault::kGoalTimeExceeded;
        endGoal(path   ? Result::PATH_TOLERANCE_VIOLATED
                : goal ? Result::GOAL_TOLERANCE_VIOLATED
                       : Result::INVALID_GOAL,
                fb.goal.reason, false);
        return;
      }
      case GoalState::kPreempted:
        preempt(std::string("preempted in the loop") + (fb.goal.reason[0] ? ": " : "") + fb.goal.reason);
        return;
      default: break;
    }
  } else if (fb.trajectory_seq == goal_.seq && isRejection(fb.last_motion_status)) {
    endGoal(fb.last_motion_status == CommandStatus::kRejectedAllInPast ? Result::OLD_HEADER_TIMESTAMP
                                                                       : Result::INVALID_GOAL,
            std::string("refused by the follower (") + toString(fb.last_motion_status) + ")" +
                (rejection.empty() ? "" : ": " + rejection),
            false);
    return;
  } else if (fb.trajectory_seq > goal_.seq || fb.stop_seq > goal_.seq) {
    preempt("replaced by a newer command");
    return;
  }

  control_msgs::FollowJointTrajectoryFeedback f;
  if (!hooks_.fill_feedback(f)) return;
  goal_.handle.publishFeedback(f);
}

}  // namespace compliant::ros_bridge
