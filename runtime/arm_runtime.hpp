// ArmRuntime: everything one arm needs inside the loop — its TrajectoryFollower, its CompliantController,
// and the lock-free channels through which non-real-time threads command it:
//
//   channel          structure                              semantics
//   trajectories     TrajectoryPool (buffers by index)      FIFO; the newest one in a cycle wins
//   setpoints        LatestValue<SetpointCommand>           latest value
//   gains            LatestValue<GainCommand>               latest value, ramped in by the controller
//   blend            LatestValue<BlendCommand>              latest value, ramped in by the controller
//   stop             atomic sequence number                 latest request
//   feedback (out)   LatestValue<ArmFeedback>               latest value, published every cycle
//
// Every command gets a sequence number from one per-arm counter at sending time; commands that reach the
// loop in the same cycle are applied in that order, so "trajectory then setpoint" means the setpoint wins.
// Each channel is single-producer: use one thread per channel (different channels may use different
// threads). feedback() has a single consumer.
#pragma once

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "control/compliant_controller.hpp"
#include "runtime/latest_value.hpp"
#include "runtime/trajectory_pool.hpp"
#include "trajectory/trajectory_follower.hpp"

namespace compliant {

// Thrown on set-up errors of the runtime layer (mismatched arms, joints, sizes). Never thrown in the loop.
class RuntimeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct SetpointCommand {
  std::uint64_t seq = 0;
  StreamSetpoint setpoint;
};
struct GainCommand {
  std::uint64_t seq = 0;
  GainSet gains;
  double ramp_time = -1.0;  // [s]; < 0 = the controller's default
};
struct BlendCommand {
  std::uint64_t seq = 0;
  double blend = 0.0;       // 0 = joint profile, 1 = task profile
  double ramp_time = -1.0;  // [s]; < 0 = the controller's default
};

// What the loop reports about one arm, published at the end of every cycle. Plain data.
struct ArmFeedback {
  std::uint64_t cycle = 0;  // loop cycle this describes
  double t = 0.0;           // [s] loop time
  FollowerMode mode = FollowerMode::kHold;
  GoalResult goal;
  bool stream_stale = false;
  ControlStatus control_status = ControlStatus::kOk;
  std::uint64_t controller_faults = 0;
  // Last command of each kind the loop applied, by sequence number (0 = none yet).
  std::uint64_t trajectory_seq = 0, setpoint_seq = 0, gains_seq = 0, blend_seq = 0, stop_seq = 0;
  CommandStatus last_motion_status = CommandStatus::kAccepted;  // of the last trajectory / setpoint
  std::uint64_t trajectories_superseded = 0;  // taken but replaced in the same cycle by a newer one
  std::uint64_t commands_rejected = 0;        // by the follower (motion) or the controller (gains, blend)
};

struct ArmRuntimeOptions {
  std::size_t trajectory_buffers = 4;  // ≥ 2: one the loop holds for a cycle, others in flight
};

// A FollowerConfig from a model: its joint names, position limits, URDF velocity limits (a non-positive
// one becomes `default_velocity`), continuous joints, and a uniform acceleration limit [rad/s²].
FollowerConfig followerConfigFor(const RobotModel& model, std::size_t max_points = 100,
                                 double max_acceleration = 10.0, double default_velocity = 1.0);

class ArmRuntime {
 public:
  // ---- Non-real-time: set-up ----
  // The controller must outlive the runtime; its model's joints must be the follower's joints (same
  // names, same order). Throws RuntimeError otherwise, TrajectoryError for a bad FollowerConfig.
  ArmRuntime(std::string name, CompliantController& controller, FollowerConfig follower_config,
             ArmRuntimeOptions options = {});
  ArmRuntime(const ArmRuntime&) = delete;
  ArmRuntime& operator=(const ArmRuntime&) = delete;

  const std::string& name() const { return name_; }
  std::size_t dof() const { return follower_.numJoints(); }
  const std::vector<std::string>& jointNames() const { return follower_.config().joint_names; }

  // ---- Non-real-time: commands (wait-free; they never block the loop) ----
  // Validates `trajectory` (follower.prepare) and queues it. Fails with a reason when it is invalid or
  // when every trajectory buffer is in flight (the loop has not consumed the earlier ones yet).
  // `seq_out` receives the command's sequence number on success; it is also the buffer's id, which the
  // follower reports back as GoalResult::trajectory_id.
  Validation sendTrajectory(const JointTrajectory& trajectory, std::uint64_t* seq_out = nullptr);
  // Publishes a streamed setpoint (n positions, optional velocities) as the latest; returns its sequence
  // number. Throws RuntimeError for a wrong size (validation of values happens in the loop).
  std::uint64_t sendSetpoint(const StreamSetpoint& setpoint);
  // Publishes a gain target, ramped in over ramp_time [s] (< 0: default). Throws RuntimeError when the
  // shape differs from the controller's gains.
  std::uint64_t sendGains(const GainSet& gains, double ramp_time = -1.0);
  // Publishes a blend value in [0, 1] between the controller's blend profiles.
  std::uint64_t sendBlend(double blend, double ramp_time = -1.0);
  // Asks for a smooth stop where the arm is (an active goal becomes preempted).
  std::uint64_t requestStop();
  // The latest feedback the loop published; returns false if there was nothing new since the last call.
  // Single consumer.
  bool pollFeedback(ArmFeedback& out);

  // ---- Real-time safe: called by the loop ----
  // First cycle: hold the measured position from t, start the controller from the measured state.
  void begin(const JointState& state, double t);
  // One cycle: apply pending commands, sample the follower at t, check tolerances, update the controller.
  const ControlOutput& step(const JointState& state, double t, double dt);
  // Ends a cycle: publishes feedback. (The trajectory buffer applied in a cycle goes back to the pool at
  // the start of the next step().)
  void finishCycle(std::uint64_t cycle, double t);

  // ---- Inspection (loop thread only, e.g. from a cycle hook) ----
  const DesiredJointState& desired() const { return desired_; }
  const TrajectoryFollower& follower() const { return follower_; }
  const CompliantController& controller() const { return *controller_; }
  // The buffer applied in the current cycle (nullptr if none); valid until the next step().
  const TrajectoryBuffer* appliedTrajectory() const {
    return held_ == TrajectoryPool::kNone ? nullptr : &pool_.ready(held_);
  }
  const GainCommand& receivedGains() const { return gains_.current(); }
  const BlendCommand& receivedBlend() const { return blend_.current(); }
  const SetpointCommand& receivedSetpoint() const { return setpoint_.current(); }
  const ArmFeedback& status() const { return status_; }

 private:
  void applyCommands(double t);
  void noteMotion(CommandStatus s);

  std::string name_;
  CompliantController* controller_;
  TrajectoryFollower follower_;
  TrajectoryPool pool_;
  int spare_ = TrajectoryPool::kNone;  // producer-held buffer (acquired, not submitted: invalid input)
  LatestValue<SetpointCommand> setpoint_;
  LatestValue<GainCommand> gains_;
  LatestValue<BlendCommand> blend_;
  LatestValue<ArmFeedback> feedback_;
  std::atomic<std::uint64_t> next_seq_{1};
  std::atomic<std::uint64_t> stop_seq_{0};

  // Loop side.
  int held_ = TrajectoryPool::kNone;  // buffer applied this cycle, released in finishCycle()
  DesiredJointState desired_;
  JointTarget target_;
  ArmFeedback status_;
};

}  // namespace compliant
