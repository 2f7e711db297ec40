// TrajectoryFollower: JointTrajectoryController semantics without ROS, for the n joints of one arm.
//
// It turns commands (whole trajectories, streamed setpoints, stop requests) into a desired joint state
// q*, q̇*, q̈* at each loop time, and judges how well the arm follows (path / goal tolerances).
//
// Semantics (see docs in the implementation file for the maths):
//  * Replacement. A trajectory takes effect at t_eff = max(now, start_time) (start_time 0 = now). Its
//    points with absolute time start + time_from_start ≤ t_eff are dropped; if none is left it is
//    rejected and the current motion carries on unchanged. Otherwise the follower runs a quintic join
//    segment from the current desired state (q*, q̇*, q̈* at t_eff, so no step in any of them) to the
//    first remaining point, then the given points with the spline their fields select. That join must
//    respect the velocity and acceleration limits (limits relaxed to the boundary values when those
//    already exceed them) unless cfg.segment_limits is kUnchecked: kReject refuses the trajectory
//    (kRejectedLimits, naming the joint and the figure), kTimeScale delays all its points by the least
//    time that makes the join fit. With a start in
//    the future, the current plan (hold, trajectory or stream) continues until start_time, as the JTC's
//    "splice at traj start". A newer command discards a queued (not yet started) trajectory. A path
//    tolerance abort of the running trajectory discards the queued one too (the arm stops).
//  * Every trajectory ends under its own id (the JTC's contract: each goal a client sent reaches a terminal
//    state it can read): succeeded or aborted by check(); preempted when a newer trajectory, a stream, a
//    stop or reset() replaces it (a queued one too: "preempted before its start"); a queued trajectory
//    discarded by the running one's path abort ends kAborted with that fault, its reason naming the aborted
//    one. (The JTC aborts its active goal on a path violation, and the active goal is the newest one accepted,
//    the queued one: ROS 1 joint_trajectory_controller_impl.h, goalCB → preemptActiveGoal, update →
//    setAborted.) resultOf(id) reads it; the last GoalHistory::kCapacity verdicts are kept.
//  * After the last point: hold its position. If the last point carries a non-zero velocity or
//    acceleration (cubic/quintic), the follower first stops smoothly from that state, then holds.
//  * Partial trajectories: joints the trajectory does not name stop smoothly from their current desired
//    state and hold (they do NOT keep following an earlier trajectory). Send every joint to keep them moving.
//  * Empty trajectory or stop(): all joints stop smoothly from the current desired state, each along
//    planStopToRest: jerk-limited ramps (a_max reached in stop_min_duration / 4) to a deceleration plateau at
//    its acceleration limit, so a joint comes to rest about v²/(2·a_max) from where the stop began, never
//    faster than max(its velocity limit, its velocity then), as the JTC's stop: hold the current state,
//    decelerate within the limits. Joints come to rest each in its own time (not synchronised).
//  * Continuous joints: points are interpolated as given, but the whole trajectory of such a joint is
//    shifted by a multiple of 2π so that its first remaining point lies within π of the current desired
//    position (the join takes the short way). Streamed setpoints are wrapped the same way. Hence q* of a
//    continuous joint is continuous, not wrapped to (−π, π]; compare angles modulo 2π downstream.
//  * Streaming: each setpoint replans a quintic from the current desired state to the setpoint (its
//    velocity if given, else rest; acceleration 0) over the shortest horizon ≥ max(time_from_start,
//    stream_min_horizon) whose quintic respects the velocity/acceleration limits. A
//    watchdog stops the arm smoothly when no setpoint arrives for longer than stream_timeout while
//    streaming; streamStale() says so, and the next setpoint resumes from the current desired state.
//
// Split as the JTC's: validation of its input in trajectory_validation.hpp (non-real-time), tolerance
// checks and result reasons in tolerances.hpp; this class swaps trajectories in, samples them, applies
// the replacement rules above and runs the stream watchdog (trajectory_follower.cpp); how each trajectory ends
// and the verdicts by id in follower_goals.cpp.
//
// Time: every real-time function takes t, seconds on the loop clock, non-decreasing from call to call.
// Call reset(q) once before the loop; per cycle: [setTrajectory / setSetpoint], sample(t), check(q, q̇, t).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "compliant/core/joint_state.hpp"
#include "compliant/trajectory/follower_config.hpp"
#include "compliant/trajectory/joint_trajectory.hpp"
#include "compliant/trajectory/spline.hpp"
#include "compliant/trajectory/tolerances.hpp"
#include "compliant/trajectory/trajectory_buffer.hpp"
#include "compliant/trajectory/trajectory_validation.hpp"

namespace compliant {

// Desired joint state, follower joint order.
using DesiredJointState = JointTarget;  // q*, q̇*, q̈* (n each), what the controller consumes

// A streamed setpoint for all n joints, follower order. Make it with TrajectoryFollower::makeSetpoint().
struct StreamSetpoint {
  Eigen::VectorXd positions;   // (n) [rad or m]
  Eigen::VectorXd velocities;  // (n) [rad/s or m/s], read only if has_velocities
  bool has_velocities = false;
  double time_from_start = 0.0;  // [s] ≥ 0: desired time to reach it (a lower bound on the horizon)
};

// What a real-time command did. Rejections leave the current motion untouched.
enum class CommandStatus {
  kAccepted,              // takes effect now
  kQueued,                // start_time in the future: takes effect then
  kStopping,              // empty trajectory: smooth stop
  kRejectedNotValidated,  // buffer was not filled by prepare()
  kRejectedShape,         // buffer / setpoint sizes differ from the follower's
  kRejectedAllInPast,     // every point lies at or before the time it would take effect
  kRejectedInvalid,       // setpoint: NaN/Inf, outside limits, negative time (see lastRejection())
  kRejectedLimits,        // trajectory: the join to its first point exceeds the velocity/acceleration limits
};
const char* toString(CommandStatus s);
// True for the kRejected* statuses: the command was refused and the current motion carries on.
bool isRejection(CommandStatus s);

enum class FollowerMode { kHold, kTrajectory, kStreaming, kStopping };
const char* toString(FollowerMode m);

class TrajectoryFollower {
 public:
  // ---- Non-real-time ----
  // Validates the configuration (throws TrajectoryError naming the bad field) and preallocates everything.
  explicit TrajectoryFollower(FollowerConfig config);

  // A buffer shaped for this follower (n joints × max_points), to be filled by prepare().
  TrajectoryBuffer makeBuffer() const;
  StreamSetpoint makeSetpoint() const;
  DesiredJointState makeDesired() const;

  // prepareTrajectory(config(), in, out): validates `in` and fills `out`, or returns the reason (ASCII, for
  // logs) and clears `out`. Does not look at the current motion; may run beside the RT functions (reads
  // config only).
  Validation prepare(const JointTrajectory& in, TrajectoryBuffer& out) const;

  // ---- Real-time safe (no allocation, no exceptions, no I/O) ----
  // Holds q (n) from time t (e.g. the measured position at start-up). Clears everything else.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, double t = 0.0);

  // Hands over a buffer filled by prepare(); copied (no allocation: same shape). See semantics above.
  CommandStatus setTrajectory(const TrajectoryBuffer& trajectory, double t);
  // Streams a setpoint (see semantics). Invalid setpoints are rejected; the reason is in lastRejection().
  CommandStatus setSetpoint(const StreamSetpoint& setpoint, double t);
  // Smooth stop from the current desired state at t; an active goal becomes kPreempted.
  void stop(double t);
  // Makes this follower's plan (mode, trajectories running and queued, stop and join segments, stream
  // watchdog, result) a copy of `other`'s, without allocating; false (nothing copied) when the two differ in
  // joints or capacity. A copy sampled at t ≥ the time `other` last ran answers what `other` will command
  // then, queued trajectories and the stream watchdog included (what query_state reports).
  bool copyPlanFrom(const TrajectoryFollower& other);

  // Desired state at loop time t (non-decreasing). Also runs time-driven transitions: a queued
  // trajectory starting, the stream watchdog.
  void sample(double t, DesiredJointState& out);

  // Compares the measured state q, dq (n each) with the desired at t and updates result(): path
  // tolerance violation → smooth stop + kAborted; arrival within goal tolerances → kSucceeded; not
  // arrived goal_time after the last point → kAborted (checks in tolerances.hpp). Returns the
  // (possibly updated) goal state.
  GoalState check(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq, double t);

  // Records that trajectory `id` (≠ 0) ends preempted, reason `why`, without having reached the follower
  // (e.g. superseded in its channel by a newer one in the same cycle), so that it too has a verdict.
  void endUnrun(std::uint64_t id, const char* why);

  // ---- Queries (real-time safe) ----
  // The running (or last) trajectory's result.
  const GoalResult& result() const { return result_; }
  // Trajectory `id`'s verdict: the running one's result(); kActive ("queued: …") for the queued one; the
  // entry of one that ended among the last GoalHistory::kCapacity; kIdle when unknown.
  GoalResult resultOf(std::uint64_t id) const;
  const GoalHistory& endedGoals() const { return ended_; }
  std::uint64_t queuedTrajectoryId() const { return has_pending_ ? pending_.id : 0; }
  FollowerMode mode() const;  // kStopping becomes kHold once the stop has come to rest
  bool streamStale() const { return stale_; }
  bool hasQueuedTrajectory() const { return has_pending_; }
  const char* lastRejection() const { return rejection_; }
  std::size_t numJoints() const { return n_; }
  const FollowerConfig& config() const { return cfg_; }
  // Loop time [s] at which the current trajectory's last point is reached (or the stop ends).
  double endTime() const;

 private:
  void evaluate(double t, DesiredJointState& out) const;
  void advance(double t);
  void planStop(double t, const DesiredJointState& from);
  // Joint j's stop to rest from `from` within its limits (planStopToRest); its duration [s].
  StopProfile stopOf(std::size_t j, const KnotState& from) const;
  // The delay [s] ≥ 0 the points of `traj` (taking effect at t_eff, from the desired state `from`) need for
  // their join to fit the limits: 0 when it fits or limits are unchecked; < 0 (and lastRejection() set) when
  // kReject refuses it.
  double joinDelay(const TrajectoryBuffer& traj, double start, double t_eff, const DesiredJointState& from);
  void activate(const DesiredJointState& from, double t_eff, double start, double delay);
  double streamHorizon(const StreamSetpoint& sp, const DesiredJointState& from, bool with_velocity) const;
  void reject(const char* fmt, ...);
  // Ends the running goal (if active) preempted, with the printed reason, into ended_.
  void preemptActive(const char* fmt, ...);
  // Drops the queued trajectory (if any); it ends preempted with the printed reason, into ended_.
  void discardQueued(const char* fmt, ...);
  // Drops the queued trajectory after the running one's abort (result_); it ends aborted alike.
  void abortQueued();

  FollowerConfig cfg_;
  std::size_t n_;
  std::vector<char> continuous_;

  // Plan being executed (all storage sized at construction).
  FollowerMode mode_ = FollowerMode::kHold;
  TrajectoryBuffer active_;   // points of the running trajectory / stream
  TrajectoryBuffer pending_;  // queued trajectory with a future start
  bool has_pending_ = false;
  double pending_delay_ = 0.0;     // [s] joinDelay of the queued trajectory, computed when it was queued
  Eigen::VectorXd abs_time_;       // (capacity) [s] loop time of each point of active_
  std::size_t first_ = 0;          // first point of active_ after t0_
  double t0_ = 0.0;                // [s] time the plan took effect
  double t_first_ = 0.0;           // [s] time of point first_ (end of the join segment)
  double t_end_ = 0.0;             // [s] time of the last point
  double stop_end_ = 0.0;          // [s] when the stop of stopped / uncommanded joints has come to rest
  std::vector<char> follow_;       // (n) 1: joint follows active_'s points; 0: runs stop_
  std::vector<Polynomial> join_;   // (n) current desired → first point, commanded joints, from t0_
  std::vector<StopProfile> stop_;  // (n) stop to rest, uncommanded joints, from t0_
  std::vector<StopProfile> tail_;  // (n) after the last point, commanded joints, from t_end_

  // Streaming.
  bool stale_ = false;
  double last_setpoint_t_ = 0.0;

  GoalResult result_;
  GoalHistory ended_;  // verdicts of the trajectories that ended, by id
  char rejection_[192] = {0};
  DesiredJointState scratch_;
};

}  // namespace compliant
