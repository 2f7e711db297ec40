#include "compliant/trajectory/trajectory_buffer.hpp"

#include <utility>

namespace compliant {

TrajectoryBuffer::TrajectoryBuffer(std::size_t n_joints, std::size_t cap)
    : time_from_start(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(cap))),
      positions(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n_joints), static_cast<Eigen::Index>(cap))),
      velocities(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n_joints), static_cast<Eigen::Index>(cap))),
      accelerations(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n_joints), static_cast<Eigen::Index>(cap))),
      commanded(n_joints, 0),
      tolerances(n_joints) {}

bool TrajectoryBuffer::copyFrom(const TrajectoryBuffer& o) {
  if (!sameShape(o)) return false;
  if (this == &o) return true;
  id = o.id;
  validated = o.validated;
  start_time = o.start_time;
  kind = o.kind;
  num_points = o.num_points;
  const auto m = static_cast<Eigen::Index>(o.num_points);
  time_from_start.head(m) = o.time_from_start.head(m);
  positions.leftCols(m) = o.positions.leftCols(m);
  velocities.leftCols(m) = o.velocities.leftCols(m);
  accelerations.leftCols(m) = o.accelerations.leftCols(m);
  for (std::size_t j = 0; j < commanded.size(); ++j) commanded[j] = o.commanded[j];
  tolerances.path_position = o.tolerances.path_position;  // same size: no reallocation
  tolerances.path_velocity = o.tolerances.path_velocity;
  tolerances.goal_position = o.tolerances.goal_position;
  tolerances.goal_velocity = o.tolerances.goal_velocity;
  tolerances.goal_time = o.tolerances.goal_time;
  return true;
}

bool TrajectoryBuffer::swap(TrajectoryBuffer& o) {
  if (!sameShape(o)) return false;
  std::swap(id, o.id);
  std::swap(validated, o.validated);
  std::swap(start_time, o.start_time);
  std::swap(kind, o.kind);
  std::swap(num_points, o.num_points);
  time_from_start.swap(o.time_from_start);
  positions.swap(o.positions);
  velocities.swap(o.velocities);
  accelerations.swap(o.accelerations);
  commanded.swap(o.commanded);
  tolerances.path_position.swap(o.tolerances.path_position);
  tolerances.path_velocity.swap(o.tolerances.path_velocity);
  tolerances.goal_position.swap(o.tolerances.goal_position);
  tolerances.goal_velocity.swap(o.tolerances.goal_velocity);
  std::swap(tolerances.goal_time, o.tolerances.goal_time);
  return true;
}

void TrajectoryBuffer::clear() {
  validated = false;
  num_points = 0;
  id = 0;
  start_time = 0.0;
  kind = SplineKind::kLinear;
}

}  // namespace compliant
