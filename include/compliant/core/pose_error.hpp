// 6-D pose error between an actual and a desired tip pose, both in the base frame: [p − p*; e_R] with the
// orientation error e_R a rotation vector of R·R*ᵀ (angle × axis, base frame). Two conventions:
//  - kRotationVector: e_R = θ·k exactly.
//  - kQuaternion: e_R = 2·vec(q_R q*⁻¹) = 2 sin(θ/2)·k, which is what the paper's code feeds its gains
//    (without the factor 2). With the factor, one stiffness [N·m/rad] means the same small-angle spring in
//    both conventions; the paper's rotational gains are halved in our profiles for that reason.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "compliant/core/spatial.hpp"

namespace compliant {

enum class OrientationError { kRotationVector, kQuaternion };

inline Vector6d poseError(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& desired,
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
