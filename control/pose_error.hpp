// 6-D pose error between an actual and a desired tip pose, both in the base frame: [p − p*; e_R] with the
// orientation error e_R a rotation vector of R·R*ᵀ (angle × axis, base frame). Two conventions:
//  - kRotationVector: e_R = θ·k exactly.
//  - kQuaternion: e_R = 2·vec(q_R q*⁻¹) = 2 sin(θ/2)·k, which is what the paper's code feeds its gains
//    (without the factor 2). With the factor, one stiffness [N·m/rad] means the same small-angle spring in
//    both conventions; the paper's rotational gains are halved in our profiles for that reason.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace compliant {

enum class OrientationError { kRotationVector, kQuaternion };

using Vector6d = Eigen::Matrix<double, 6, 1>;

Vector6d poseError(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& desired,
                   OrientationError convention);

}  // namespace compliant
