// 04 — a whole trajectory with tolerances, and its result: what a FollowJointTrajectory goal does, without ROS.
//
// The left arm of the simulated Frank gets a JointTrajectory (the shape MoveIt plans): J2 and J4 out and
// back, two waypoints with velocities (cubic segments), a path tolerance (how far the arm may lag the plan
// while it runs) and a goal tolerance (how close it must be at the end, within goal_time_tolerance).
// sendTrajectory() validates it against the joint limits before it reaches the loop; the loop's follower
// samples it and checks the tolerances every cycle; the feedback reports the result. Then two goals that
// fail: one too fast for the acceleration limit (refused at sending) and one with a path tolerance the arm
// cannot keep (aborted while it runs, the arm stopped smoothly).
//
//     build/examples/example_04_trajectory [DATA_DIR]   (the source tree by default)
#include <algorithm>
#include <cstdio>

#include "simulated_frank.hpp"

namespace {

// Two joints of the left arm, from `q0` [rad] out by `reach` and back, in `duration` [s]; path and goal
// tolerances `path` and `goal` [rad] on both.
compliant::JointTrajectory swing(const Eigen::VectorXd& q0, double reach, double duration, double path, double goal) {
  compliant::JointTrajectory traj;
  traj.joint_names = {"left_joint_2", "left_joint_4"};
  const double j2 = q0[1], j4 = q0[3];
  traj.points = {{0.5 * duration, {j2 + reach, j4 - reach}, {0.0, 0.0}, {}}, {duration, {j2, j4}, {0.0, 0.0}, {}}};
  for (const std::string& name : traj.joint_names) {
    traj.path_tolerance.push_back({name, path, 0.0});   // 0: velocity not checked
    traj.goal_tolerance.push_back({name, goal, 0.05});  // [rad], [rad/s]
  }
  traj.goal_time_tolerance = 1.0;  // [s] after the last point to arrive
  return traj;
}

// Sends `traj` to arm 0 and runs the loop until its goal ends (or 10 s); prints the outcome.
void execute(example::SimulatedFrank& frank, const compliant::JointTrajectory& traj, const char* what) {
  compliant::ArmRuntime& left = *frank.arms[0];
  std::uint64_t id = 0;
  const compliant::Validation v = left.sendTrajectory(traj, &id);
  if (!v) {
    std::printf("%s: refused at sending: %s\n", what, v.reason.c_str());
    return;
  }
  const double t0 = frank.loop->lastSample().t;
  compliant::ArmFeedback feedback;
  double worst = 0.0;  // largest |q − q*| of a joint [rad] while the goal ran
  for (int k = 0; k < 10000; ++k) {
    const compliant::ArmSample& arm = frank.step().arms[0];
    worst = std::max(worst, (arm.q - arm.q_d).cwiseAbs().maxCoeff());
    left.pollFeedback(feedback);
    const compliant::GoalResult& goal = feedback.goal;
    if (goal.trajectory_id == id && goal.state != compliant::GoalState::kActive) break;
  }
  std::printf("%s: %s after %.3f s, largest |q - q*| %.2f mrad; %s\n", what, compliant::toString(feedback.goal.state),
              feedback.t - t0, 1e3 * worst, feedback.goal.reason);
}

}  // namespace

int main(int argc, char** argv) {
  example::SimulatedFrank frank(argc > 1 ? argv[1] : COMPLIANT_SOURCE_DIR, "joint");
  const Eigen::VectorXd q0 = frank.step().arms[0].q;  // the first cycle holds the home pose

  execute(frank, swing(q0, 0.3, 2.0, 0.05, 0.01), "0.3 rad out and back in 2 s");
  execute(frank, swing(q0, 0.3, 0.2, 0.05, 0.01), "the same in 0.2 s");
  execute(frank, swing(q0, 0.3, 2.0, 0.015, 0.01), "path tolerance 15 mrad");
  return 0;
}
