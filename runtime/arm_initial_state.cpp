// ArmRuntime's rule for the initial desired position — finite, and within the follower's position limits
// widened by ArmRuntimeOptions::initial_position_tolerance — shared by the set-up check (throws) and the
// loop's first cycle (refuses, with the reason in a fixed buffer).
#include <cmath>
#include <cstdio>

#include "compliant/runtime/arm_runtime.hpp"

namespace compliant {

bool ArmRuntime::initialPositionAcceptable(const Eigen::Ref<const Eigen::VectorXd>& q, char* why,
                                           std::size_t size) const {
  const FollowerConfig& c = follower_.config();
  const auto n = static_cast<Eigen::Index>(follower_.numJoints());
  if (q.size() != n) {
    std::snprintf(why, size, "arm '%s': initial position refused: expected %ld values, got %ld", name_.c_str(),
                  static_cast<long>(n), static_cast<long>(q.size()));
    return false;
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const char* joint = c.joint_names[static_cast<std::size_t>(j)].c_str();
    if (!std::isfinite(q[j])) {
      std::snprintf(why, size, "arm '%s': initial position refused: joint '%s' is %g (not finite)", name_.c_str(),
                    joint, q[j]);
      return false;
    }
    if (c.continuous[static_cast<std::size_t>(j)]) continue;
    if (q[j] < c.lower_limits[j] - initial_tolerance_ || q[j] > c.upper_limits[j] + initial_tolerance_) {
      std::snprintf(why, size,
                    "arm '%s': initial position refused: joint '%s' at %.6g is outside its position limits "
                    "[%.6g, %.6g]",
                    name_.c_str(), joint, q[j], c.lower_limits[j], c.upper_limits[j]);
      return false;
    }
  }
  why[0] = '\0';
  return true;
}

void ArmRuntime::checkInitialPosition(const Eigen::VectorXd& q) const {
  char why[sizeof refusal_];  // its own buffer: the loop may be using refusal_
  if (!initialPositionAcceptable(q, why, sizeof why)) throw RuntimeError(why);
}

}  // namespace compliant
