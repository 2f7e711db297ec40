#include "control/pose_error.hpp"

#include <cmath>

namespace compliant {

Vector6d poseError(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& desired,
                   OrientationError convention) {
  Vector6d e;
  e.head<3>() = actual.translation() - desired.translation();
  Eigen::Quaterniond q(actual.linear() * desired.linear().transpose());
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the short way: θ ∈ [0, π]
  const Eigen::Vector3d v = q.vec();
  if (convention == OrientationError::kQuaternion) {
    e.tail<3>() = 2.0 * v;
  } else {
    const double s = v.norm();
    // θ·k = 2·atan2(|v|, w)·v/|v|; the ratio tends to 2/w for tiny angles.
    e.tail<3>() = s > 1e-12 ? (2.0 * std::atan2(s, q.w()) / s) * v : (2.0 / q.w()) * v;
  }
  return e;
}

}  // namespace compliant
