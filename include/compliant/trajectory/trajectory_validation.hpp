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
  double time_scale = 1.0;  // s ≥ 1 the trajectory was slowed down by (SegmentLimitPolicy::kTimeScale)
  explicit operator bool() const { return ok; }
};

// ---- Non-real-time (allocates, throws) ----
// `c` with the optional fields filled in (continuous and default tolerances sized n); throws
// TrajectoryError naming the bad field ("expected X, got Y").
FollowerConfig checkedConfig(FollowerConfig c);

// Validates `in` against the joint names, limits and capacity of `cfg` (a checkedConfig()), and fills
// `out` (follower order, defaults for unspecified tolerances, validated = true). On rejection returns
// the reason and clears `out`. Reads `cfg` only, so it may run beside the real-time functions.
//
// Limits: every position within [lower, upper] (continuous joints excepted), every given velocity within
// max_velocity, and (cfg.segment_limits kReject or kTimeScale) every segment's spline (the one its points' fields
// select: linear, cubic, quintic) within max_velocity and — cubic and quintic — max_acceleration at 64 points per
// segment (a linear trajectory's velocity steps at its knots are its semantics, as in the JTC, and are not an
// acceleration). A segment beyond the limits rejects the trajectory ("points[2]->points[3] of joint 'j': velocity 3.1
// rad/s exceeds the limit 1.4 rad/s"), or with kTimeScale slows it down (Validation::time_scale says by how much). The
// join from the arm's desired state to the first point is checked by the follower when the trajectory takes effect
// (TrajectoryFollower::setTrajectory, CommandStatus::kRejectedLimits).
Validation prepareTrajectory(const FollowerConfig& cfg, const JointTrajectory& in, TrajectoryBuffer& out);

}  // namespace compliant
