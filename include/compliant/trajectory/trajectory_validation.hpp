// Validation on the non-real-time side, as the JTC's init_joint_trajectory.h: a FollowerConfig once at
// set-up, and each JointTrajectory before it is copied, in follower order, into a preallocated
// TrajectoryBuffer. Everything that builds a message string lives here; the real-time side only copies
// the result (TrajectoryFollower::setTrajectory refuses buffers this has not validated).
#pragma once

#include <string>

#include "compliant/trajectory/follower_config.hpp"
#include "compliant/trajectory/joint_trajectory.hpp"
#include "compliant/trajectory/trajectory_buffer.hpp"

namespace compliant {

// Result of a non-real-time validation: ok, or the reason it was rejected.
struct Validation {
  bool ok = true;
  std::string reason;
  explicit operator bool() const { return ok; }
};

// ---- Non-real-time (allocates, throws) ----
// `c` with the optional fields filled in (continuous and default tolerances sized n); throws
// TrajectoryError naming the bad field ("expected X, got Y").
FollowerConfig checkedConfig(FollowerConfig c);

// Validates `in` against the joint names, limits and capacity of `cfg` (a checkedConfig()), and fills
// `out` (follower order, defaults for unspecified tolerances, validated = true). On rejection returns
// the reason and clears `out`. Reads `cfg` only, so it may run beside the real-time functions.
Validation prepareTrajectory(const FollowerConfig& cfg, const JointTrajectory& in, TrajectoryBuffer& out);

}  // namespace compliant
