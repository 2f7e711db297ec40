// Fixed-size spatial vectors and matrices: twists, wrenches and pose errors stack [linear; angular]
// (x, y, z, then rx, ry, rz), in the base frame unless a comment says otherwise.
#pragma once

#include <Eigen/Core>

namespace compliant {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

}  // namespace compliant
