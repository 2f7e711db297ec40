// Input types for the trajectory layer, as a planner (MoveIt, an optimiser, a ROS adapter) hands them
// over: joint names, points, optional tolerances. These use std::vector and std::string and live on the
// non-real-time side only; TrajectoryFollower::prepare() validates one and copies it into a preallocated
// TrajectoryBuffer, which is what crosses into the real-time loop.
#pragma once

#include <string>
#include <vector>

namespace compliant {

// One waypoint. Values are in the order of JointTrajectory::joint_names.
struct JointTrajectoryPoint {
  double time_from_start = 0.0;       // [s] after JointTrajectory::start_time; ≥ 0, strictly increasing
  std::vector<double> positions;      // (m) [rad or m]
  std::vector<double> velocities;     // (m) [rad/s or m/s], or empty
  std::vector<double> accelerations;  // (m) [rad/s² or m/s²], or empty (needs velocities)
};

// Per-joint tolerance, like control_msgs/JointTolerance: > 0 sets the bound, 0 = not checked for that joint;
// negative values are rejected.
struct JointTolerance {
  std::string name;
  double position = 0.0;  // [rad or m]
  double velocity = 0.0;  // [rad/s or m/s]
};

// A trajectory for m ≤ n joints of a follower. All points must carry the same fields; the fields select
// the segment spline: positions → linear, + velocities → cubic, + accelerations → quintic.
// An empty `points` means "stop smoothly where you are".
struct JointTrajectory {
  std::vector<std::string> joint_names;  // (m), each a joint of the follower, no duplicates
  std::vector<JointTrajectoryPoint> points;
  double start_time = 0.0;  // [s] on the loop clock; 0 = when the follower receives it

  // Optional: replace the follower's default tolerance for the named joints (others keep the default).
  std::vector<JointTolerance> path_tolerance;
  std::vector<JointTolerance> goal_tolerance;
  double goal_time_tolerance = -1.0;  // [s] after the last point; < 0 = use the follower's default
};

}  // namespace compliant
