// 6-D pose error between an actual and a desired tip pose, both in the base frame: [p − p*; e_R] with the
// orientation error e_R a rotation vector of R·R*ᵀ (angle × axis, base frame). Three conventions:
//  - kRotationVector: e_R = θ·k exactly.
//  - kQuaternion: e_R = 2·vec(q_R q*⁻¹) = 2 sin(θ/2)·k. With the factor 2, one stiffness [N·m/rad] means the
//    same small-angle spring as kRotationVector; the paper's rotational gains are halved in our profiles.
//  - kQuaternionVector: e_R = vec(q_R q*⁻¹) = sin(θ/2)·k, half of kQuaternion: what the paper's code feeds
//    its raw gains (−Rn·vec(quat_n⁻¹ ⊗ quat_d), prior_art.md §1), so its 45 N·m/rad acts as 22.5 on θ.
//  The quaternion's sign is aligned (w ≥ 0) in all three: the short way, θ ∈ [0, π].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "compliant/core/spatial.hpp"

namespace compliant {

enum class OrientationError { kRotationVector, kQuaternion, kQuaternionVector };

inline Vector6d poseError(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& desired,
                          OrientationError convention) {
  Vector6d e;
  e.head<3>() = actual.translation() - desired.translation();
  Eigen::Quaterniond q(actual.linear() * desired.linear().transpose());
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the short way: θ ∈ [0, π]
  const Eigen::Vector3d v = q.vec();
  if (convention == OrientationError::kQuaternion) {
    e.tail<3>() = 2.0 * v;
  } else if (convention == OrientationError::kQuaternionVector) {
    e.tail<3>() = v;
  } else {
    const double s = v.norm();
    // θ·k = 2·atan2(|v|, w)·v/|v|; the ratio tends to 2/w for tiny angles.
    e.tail<3>() = s > 1e-12 ? (2.0 * std::atan2(s, q.w()) / s) * v : (2.0 / q.w()) * v;
  }
  return e;
}

}  // namespace compliant
