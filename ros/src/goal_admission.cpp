#include "compliant_control_ros/goal_admission.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "compliant/trajectory/trajectory_buffer.hpp"
#include "compliant/trajectory/trajectory_validation.hpp"

namespace compliant::ros_bridge {

namespace {

using Result = control_msgs::FollowJointTrajectoryResult;

bool finite(double x) { return std::isfinite(x); }

int indexOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

GoalAdmission rejected(int error_code, std::string why) {
  GoalAdmission a;
  a.error_code = error_code;
  a.error_string = std::move(why);
  return a;
}

int errorCodeOf(Check::Kind kind) {
  switch (kind) {
    case Check::kInvalidJoints: return Result::INVALID_JOINTS;
    case Check::kOldTimestamp: return Result::OLD_HEADER_TIMESTAMP;
    default: return Result::INVALID_GOAL;
  }
}

}  // namespace

GoalAdmission admitGoal(const control_msgs::FollowJointTrajectoryGoal& goal, const AdmissionContext& arm) {
  const std::vector<std::string>& joints = arm.follower.joint_names;
  if (goal.trajectory.joint_names.empty()) {  // as the JTC: a goal must name the joints it is for
    return rejected(Result::INVALID_JOINTS, "trajectory.joint_names is empty; this arm's joints are " +
                                                joinNames(joints) +
                                                " (to stop the arm, send a goal with the joint names and no points)");
  }
  GoalAdmission a;
  JointTrajectory& t = a.trajectory;
  Check c = admitTrajectory(goal.trajectory, arm, t);
  const Tolerances& d = arm.follower.default_tolerances;  // sized n (checkedConfig): a goal's 0 means these
  if (c)
    c = toTolerances(goal.path_tolerance, joints, d.path_position, d.path_velocity, "path_tolerance", t.path_tolerance);
  if (c)
    c = toTolerances(goal.goal_tolerance, joints, d.goal_position, d.goal_velocity, "goal_tolerance", t.goal_tolerance);
  if (!c) return rejected(errorCodeOf(c.kind), c.reason);
  t.goal_time_tolerance = toGoalTimeTolerance(goal.goal_time_tolerance);
  // The follower's own validation, here so that a goal it would refuse is rejected before the goal is
  // accepted and before it ends anything (Cartesian control, the active goal). ArmRuntime::sendTrajectory
  // validates again (the library trusts no caller); only "every buffer in flight" is left for it to refuse.
  if (!t.points.empty()) {
    TrajectoryBuffer scratch(joints.size(), arm.follower.max_points);
    const Validation v = prepareTrajectory(arm.follower, t, scratch);
    if (!v) return rejected(Result::INVALID_GOAL, v.reason);
  }
  return a;
}

Check admitTrajectory(const trajectory_msgs::JointTrajectory& msg, const AdmissionContext& arm, JointTrajectory& out) {
  const std::vector<std::string>& joints = arm.follower.joint_names;
  // header.stamp on the loop clock (the follower's start_time); 0, or no loop time observed yet, is now.
  const bool stamped = !msg.header.stamp.isZero() && arm.clock.valid();
  const double start_time = stamped ? std::max(arm.clock.toLoop(msg.header.stamp), 1e-9) : 0.0;
  Check c = toJointTrajectory(msg, joints, start_time, arm.allow_partial_joints, out);
  if (!c) return c;
  // An empty trajectory (stop) is harmless and still admitted while a collision reaction holds the arm.
  if (!out.points.empty() && !arm.held.empty()) return Check::fail(Check::kInvalidGoal, arm.held);
  c = checkLimits(out, joints, arm.limits);
  if (!c) return c;
  // Nothing left to execute: refused here, before anything is preempted (the follower would refuse it in
  // the loop, after the active goal had been canceled). As the JTC: INVALID_GOAL when the trajectory starts
  // now (header.stamp 0) and its last point is at time_from_start 0; OLD_HEADER_TIMESTAMP for an old stamp.
  if (!out.points.empty() && out.start_time == 0.0 && !(out.points.back().time_from_start > 1e-9)) {
    return Check::fail(Check::kInvalidGoal, "every point lies in the past: the last point's time_from_start is " +
                                                std::to_string(out.points.back().time_from_start) +
                                                " s with header.stamp 0 (= now); nothing left to execute");
  }
  if (!out.points.empty() && stamped) {
    const double end = arm.clock.toLoop(msg.header.stamp) + out.points.back().time_from_start;
    const double now = arm.clock.latestLoopTime();
    if (end <= now) {
      return Check::fail(Check::kOldTimestamp, "header.stamp " + std::to_string(msg.header.stamp.toSec()) +
                                                   " plus the last point's time lies " + std::to_string(now - end) +
                                                   " s in the past: nothing left to execute");
    }
  }
  return {};
}

Check checkLimits(const JointTrajectory& t, const std::vector<std::string>& arm_joints, const InputLimits& lim) {
  std::vector<int> index(t.joint_names.size());
  for (std::size_t i = 0; i < t.joint_names.size(); ++i) index[i] = indexOf(arm_joints, t.joint_names[i]);
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const auto& p = t.points[k];
    for (std::size_t i = 0; i < index.size() && i < p.positions.size(); ++i) {
      const int j = index[i];
      if (j < 0) continue;
      const double x = p.positions[i];
      if (!finite(x))
        return Check::fail(Check::kInvalidGoal, "points[" + std::to_string(k) + "].positions of joint '" +
                                                    t.joint_names[i] + "': not finite");
      if (!lim.continuous[j] && (x < lim.lower[j] + lim.position_margin || x > lim.upper[j] - lim.position_margin)) {
        std::ostringstream s;
        s << "points[" << k << "].positions of joint '" << t.joint_names[i] << "': " << x << " rad beyond the limits ["
          << lim.lower[j] << ", " << lim.upper[j] << "]";
        if (lim.position_margin > 0.0) s << " less the margin " << lim.position_margin << " rad";
        return Check::fail(Check::kInvalidGoal, s.str());
      }
      if (i < p.velocities.size() && std::abs(p.velocities[i]) > lim.max_velocity[j]) {
        std::ostringstream s;
        s << "points[" << k << "].velocities of joint '" << t.joint_names[i] << "': |" << p.velocities[i]
          << "| rad/s exceeds the velocity limit " << lim.max_velocity[j] << " rad/s";
        return Check::fail(Check::kInvalidGoal, s.str());
      }
    }
    // Implied velocity between points (linear segments are what the positions alone promise).
    if (k > 0) {
      const auto& a = t.points[k - 1];
      const double dt = p.time_from_start - a.time_from_start;
      if (!(dt > 0.0)) continue;  // the follower reports non-increasing times
      for (std::size_t i = 0; i < index.size() && i < p.positions.size() && i < a.positions.size(); ++i) {
        const int j = index[i];
        if (j < 0 || lim.continuous[j]) continue;
        const double v = std::abs(p.positions[i] - a.positions[i]) / dt;
        if (v > lim.max_velocity[j]) {
          std::ostringstream s;
          s << "points[" << k - 1 << "] -> points[" << k << "] of joint '" << t.joint_names[i] << "': moving "
            << std::abs(p.positions[i] - a.positions[i]) << " rad in " << dt << " s needs " << v
            << " rad/s, beyond the velocity limit " << lim.max_velocity[j] << " rad/s";
          return Check::fail(Check::kInvalidGoal, s.str());
        }
      }
    }
  }
  return {};
}

Check toTolerances(const std::vector<control_msgs::JointTolerance>& in, const std::vector<std::string>& arm_joints,
                   const Eigen::VectorXd& default_position, const Eigen::VectorXd& default_velocity, const char* field,
                   std::vector<JointTolerance>& out) {
  out.clear();
  for (const auto& t : in) {
    const int j = indexOf(arm_joints, t.name);
    if (j < 0) return Check::fail(Check::kInvalidJoints, std::string(field) + ": unknown joint '" + t.name + "'");
    if (!finite(t.position) || !finite(t.velocity) || !finite(t.acceleration))
      return Check::fail(Check::kInvalidGoal, std::string(field) + " of joint '" + t.name + "': not finite");
    auto pick = [](double ros_value, double dflt) {
      return ros_value > 0.0 ? ros_value : ros_value < 0.0 ? 0.0 : dflt;
    };
    JointTolerance c;
    c.name = t.name;
    c.position = pick(t.position, default_position.size() > j ? default_position[j] : 0.0);
    c.velocity = pick(t.velocity, default_velocity.size() > j ? default_velocity[j] : 0.0);
    out.push_back(c);
  }
  return {};
}

double toGoalTimeTolerance(const ros::Duration& d) {
  const double s = d.toSec();
  return s > 0.0 ? s : s < 0.0 ? 0.0 : -1.0;
}

}  // namespace compliant::ros_bridge
