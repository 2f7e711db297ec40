// TrajectoryBuffer: a validated trajectory in the follower's joint order, in storage preallocated for a
// fixed number of joints and points. It is the unit handed from the non-real-time side (which fills it
// with TrajectoryFollower::prepare) to the real-time loop (TrajectoryFollower::setTrajectory).
//
// Hand-over without allocation: two buffers built with the same (n, capacity) copy-assign (operator= or
// copyFrom) and swap without touching the heap, so a lock-free mailbox can hold a few of them, let the
// producer fill one and the loop take it.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "compliant/trajectory/spline.hpp"
#include "compliant/trajectory/tolerances.hpp"

namespace compliant {

class TrajectoryBuffer {
 public:
  // Non-real-time: allocates storage for n joints and up to `capacity` points.
  TrajectoryBuffer(std::size_t n_joints, std::size_t capacity);

  // Real-time safe when both buffers have the same numJoints() and capacity(): copies the used points
  // only. Returns false (and leaves *this unchanged) on a shape mismatch.
  bool copyFrom(const TrajectoryBuffer& other);
  // Real-time safe, O(1): exchanges contents (storage pointers) with `other` of the same shape.
  bool swap(TrajectoryBuffer& other);

  std::size_t numJoints() const { return commanded.size(); }
  std::size_t capacity() const { return static_cast<std::size_t>(time_from_start.size()); }
  std::size_t size() const { return num_points; }
  bool sameShape(const TrajectoryBuffer& o) const { return numJoints() == o.numJoints() && capacity() == o.capacity(); }
  // Marks the buffer empty and unvalidated (keeps the storage).
  void clear();

  // Contents, filled by TrajectoryFollower::prepare(). Columns ≥ num_points are unused.
  std::uint64_t id = 0;     // caller's tag, reported back in GoalResult::trajectory_id
  bool validated = false;   // set by prepare(); setTrajectory() refuses buffers without it
  double start_time = 0.0;  // [s] loop clock; 0 = when the follower receives it
  SplineKind kind = SplineKind::kLinear;
  std::size_t num_points = 0;
  Eigen::VectorXd time_from_start;  // (capacity) [s], strictly increasing
  Eigen::MatrixXd positions;        // (n × capacity) [rad or m]
  Eigen::MatrixXd velocities;       // (n × capacity) [rad/s or m/s], used if kind ≥ kCubic
  Eigen::MatrixXd accelerations;    // (n × capacity) [rad/s² or m/s²], used if kind == kQuintic
  std::vector<char> commanded;      // (n) 1 if the trajectory names this joint; others stop and hold
  Tolerances tolerances;
};

}  // namespace compliant
