// The Kinova Gen3 the tests share: its home posture (Kinova's "Home": 0, 15°, 180°, −130°, 0, 55°, 90°) [rad].
#pragma once

#include <Eigen/Core>

namespace compliant::test {

inline const Eigen::VectorXd kGen3Home =
    (Eigen::VectorXd(7) << 0, 0.26179939, 3.14159265, -2.26892803, 0, 0.95993109, 1.57079633).finished();

}  // namespace compliant::test
