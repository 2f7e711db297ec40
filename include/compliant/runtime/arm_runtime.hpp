// ArmRuntime: everything one arm needs inside the loop — its TrajectoryFollower, its CompliantController,
// and the lock-free channels through which non-real-time threads command it:
//
//   channel          structure                              semantics
//   trajectories     TrajectoryPool (buffers by index)      FIFO; the newest one in a cycle wins
//   setpoints        LatestValue<SetpointCommand>           latest value
//   gains            LatestValue<GainCommand>               latest value, ramped in by the controller
//   blend            LatestValue<BlendCommand>              latest value, ramped in by the controller
//   stop             atomic sequence number                 latest request
//   reference source LatestValue<ReferenceSourceCommand>   latest value, adopted at the start of a cycle
//   collision reset  LatestValue<CollisionResetCommand>    latest request → controller.resetCollision(ramp)
//   contact scale    LatestValue<ContactScaleCommand>      latest value → controller.setContactScale(k)
//   feedback (out)   LatestValue<ArmFeedback>               latest value, published every cycle
//
// Every command gets a sequence number from one per-arm counter at sending time; commands that reach the
// loop in the same cycle are applied in that order, so "trajectory then setpoint" means the setpoint wins.
// Each channel is single-producer: use one thread per channel (different channels may use different
// threads; a cycle hook of the loop counts as a thread of its own). feedback() has a single consumer.
//
// Reference source (optional). Instead of the follower's sample, the arm's desired state can be computed in
// the loop itself, every cycle, by a ReferenceSource: an in-loop policy, a teleoperation front-end, the
// target generator of a simulated scenario. The per-cycle order becomes
//     adopt a source change → commands → source.reference(t, measured) → controller.update
// While a source drives the arm:
//   * the follower is neither sampled nor checked (tolerances do not apply); an active goal is preempted
//     when the source takes over;
//   * gains and blend apply as usual;
//   * trajectories and setpoints wait in their channels (a trajectory sent now runs after the hand-back;
//     sendTrajectory fails once every buffer is waiting);
//   * requestStop() ends the source's control: the arm hands back as below and the follower holds.
// Hand-back (setReferenceSource(nullptr), or a stop): the desired state continues from the source's last
// output without a step. If that output was moving (q̇* or q̈* ≠ 0), every joint stops to rest along
// fitStopToRest (continuous in q*, q̇*, q̈*; one duration for all joints, from the follower's acceleration
// limits), then the follower holds where the stop ended; if it was at rest, the follower holds its q* at
// once. Trajectories and setpoints waiting in their channels apply from the cycle in which the follower
// holds again.
//
// Collision (the controller's options.collision; collision_options.hpp). With reaction stop or float, in the
// cycle the controller latches an event the arm stops being driven: a running goal ends kAborted (fault
// kStopped, the reason names the event; ArmFeedback::collision_aborted_id says which trajectory), the follower
// plans a stop (a queued trajectory is discarded with it and ends kAborted too, fault kStopped, in
// ArmFeedback::ended_goals), a reference source is detached. Until the latch is
// reset, trajectories and setpoints that reach the loop are refused (kRejectedInvalid, lastRejection() says
// why) and reference sources are not adopted: the reaction owns the arm, and a target that moved on while it
// held would pull the arm there when the law resumes. sendCollisionReset() clears the latch; the follower then
// holds the measured position, so the law fades back in towards where the arm is, and motion commands apply
// again (those sent after the reset, by sequence number, in the same cycle included). With reaction ignore
// nothing of this happens: the event is only reported.
#pragma once

#include "compliant/core/error.hpp"

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "compliant/control/compliant_controller.hpp"
#include "compliant/runtime/latest_value.hpp"
#include "compliant/runtime/trajectory_pool.hpp"
#include "compliant/trajectory/spline.hpp"
#include "compliant/trajectory/trajectory_follower.hpp"

namespace compliant {

// Thrown on set-up errors of the runtime layer (mismatched arms, joints, sizes). Never thrown in the loop.
class RuntimeError : public Error {
 public:
  using Error::Error;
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
struct CollisionResetCommand {
  std::uint64_t seq = 0;
  double ramp_time = -1.0;  // [s] the reaction fades out and the law's gains ramp up; < 0 = the controller's default
};
struct ContactScaleCommand {
  std::uint64_t seq = 0;
  double scale = 1.0;  // every collision threshold × scale, in (0, ∞]; ∞ = detection off (intentional contact)
};
struct BlendCommand {
  std::uint64_t seq = 0;
  double blend = 0.0;       // 0 = joint profile, 1 = task profile
  double ramp_time = -1.0;  // [s]; < 0 = the controller's default
};

// What the loop reports about one arm, published at the end of every cycle. Plain data.
struct ArmFeedback {
  std::uint64_t cycle = 0;                  // loop cycle this describes
  double t = 0.0;                           // [s] loop time
  FollowerMode mode = FollowerMode::kHold;  // the follower's; kStopping during a hand-back stop
  GoalResult goal;                          // the running (or last) trajectory's, as goalResult()
  // Every trajectory's verdict under its own id (TrajectoryFollower::resultOf, with a collision's abort in
  // place of the follower's preemption, for the running and the queued trajectory alike): the last
  // GoalHistory::kCapacity that ended, and the one queued behind the running one (0 = none). Fixed storage.
  GoalHistory ended_goals;
  std::uint64_t queued_trajectory_id = 0;
  bool stream_stale = false;
  ControlStatus control_status = ControlStatus::kOk;
  std::uint64_t controller_faults = 0;
  // Last command of each kind the loop applied, by sequence number (0 = none yet).
  std::uint64_t trajectory_seq = 0, setpoint_seq = 0, gains_seq = 0, blend_seq = 0, stop_seq = 0;
  CommandStatus last_motion_status = CommandStatus::kAccepted;  // of the last trajectory / setpoint
  std::uint64_t trajectories_superseded = 0;                    // taken but replaced in the same cycle by a newer one
  std::uint64_t commands_rejected = 0;  // by the follower (motion) or the controller (gains, blend)
  // Reference source: sequence number of the last source change the loop adopted (0 = none yet), whether
  // a source is in use (false: the loop no longer calls it, its owner may destroy it), and whether the
  // hand-back stop is running (trajectories and setpoints wait until it is over).
  std::uint64_t reference_source_seq = 0;
  bool reference_source_active = false;
  bool handing_back = false;
  // Collision monitoring: all false / kNone / zero when the controller's options.collision is off.
  // external_torque is sized (n) at construction (every copy between feedbacks is allocation-free).
  bool collision_monitoring = false;            // options.collision.enabled
  bool collision = false;                       // an event is latched (until a collision reset)
  bool collision_reacting = false;              // the reaction (stop, float) is in the command, fully or fading out
  CollisionEvent collision_event;               // the latched event; its time is the controller's clock (time())
  double collision_loop_time = 0.0;             // [s] loop time of the cycle the latest event latched (0: none yet)
  std::uint64_t collisions = 0;                 // events latched since construction
  std::uint64_t collision_aborted_id = 0;       // trajectory id of the last goal a collision aborted (0 = none)
  Eigen::VectorXd external_torque;              // r, estimated τ_ext (n) [N·m], joint order
  Vector6d external_wrench = Vector6d::Zero();  // F̂ [N; N·m] at the tip, base-aligned (axes of the base frame)
  double contact_scale = 1.0;                   // the threshold scale in force
  std::uint64_t collision_reset_seq = 0, contact_scale_seq = 0;  // last of each the loop applied (0 = none)

  // Trajectory `id`'s verdict (the id sendTrajectory gave): `goal` when it is the running one, kActive
  // ("queued: …") when it waits behind it, its entry in ended_goals once it ended; kIdle when not known (the
  // loop has not taken it yet, it was superseded in the cycle it arrived, or it ended kCapacity goals ago).
  GoalResult resultOf(std::uint64_t id) const;
};

// A desired-state generator that runs inside the loop (real-time safe: no allocation, lock, I/O or
// exception in its functions). See "Reference source" above. Implementations own whatever they need
// (models, workspaces) and size it before the loop starts.
class ReferenceSource {
 public:
  virtual ~ReferenceSource() = default;
  // Called once in the cycle in which the source takes over, before its first reference(): `current` is
  // the arm's desired state until now (the follower's, the previous source's, or a hand-back stop), at
  // loop time t [s], so a source can start from it without a step. `measured` is this cycle's state.
  virtual void begin(double t, const JointState& measured, const DesiredJointState& current) {
    (void)t;
    (void)measured;
    (void)current;
  }
  // Every cycle while attached: the desired q* [rad], q̇* [rad/s], q̈* [rad/s²] at loop time t [s], in the
  // arm's joint order. `out` arrives sized (n) and holding the previous cycle's values; keep the sizes.
  // Non-finite values make the controller fault (safe command), as any bad target does.
  virtual void reference(double t, const JointState& measured, DesiredJointState& out) = 0;
};

struct ReferenceSourceCommand {
  std::uint64_t seq = 0;
  ReferenceSource* source = nullptr;  // nullptr: back to the follower
};

struct ArmRuntimeOptions {
  std::size_t trajectory_buffers = 4;  // ≥ 2: one the loop holds for a cycle, others in flight
  // The initial desired state (the position held from the first cycle) must be finite and within the
  // follower's position limits widened by this much [rad or m] (continuous joints: finite only). ≥ 0.
  double initial_position_tolerance = 0.0;
  // See "Collision" above: true (default) — an event with reaction stop/float aborts the goal, stops the
  // follower, detaches a reference source and refuses motion until the reset. false — the runtime only
  // reports it (the follower or source goes on beneath the reaction, as a caller that drives the reset and
  // the targets itself may want, e.g. a scenario script).
  bool collision_takes_arm = true;
};

// A FollowerConfig from a model: its joint names, position limits, URDF velocity limits (a non-positive
// one becomes `default_velocity`), continuous joints, and a uniform acceleration limit [rad/s²].
FollowerConfig followerConfigFor(const RobotModel& model, std::size_t max_points = 100, double max_acceleration = 10.0,
                                 double default_velocity = 1.0);

// Sources, one job each: arm_runtime.cpp (construction, the cycle), arm_channels.cpp (the senders and the
// loop's take of what arrived, in sequence order), arm_hand_back.cpp (reference source, hand-back),
// arm_collision.cpp (collision ownership), arm_initial_state.cpp (the initial-position rule).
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
  // Publishes a gain target, ramped in over ramp_time [s] (< 0: default). Refused when sent — ok = false, the
  // reason naming the arm, the field, the joint or element and the value ("arm 'left': gains refused:
  // task_stiffness: not positive semi-definite (eigenvalue -1000)"), nothing sent, the arm keeping its gains —
  // when the set breaks the gain rules (checkGains, gains.hpp: shape, signs, PSD task matrices, a stable
  // observer, scales in [0, 1]) or ramp_time is NaN or ±∞. `seq_out` receives the sequence number. Allocation
  // free for a set of the controller's shape (a hook in the loop may send).
  Validation sendGains(const GainSet& gains, double ramp_time, std::uint64_t* seq_out);
  // The same, returning the sequence number; throws RuntimeError with the refusal's reason (for a set of another
  // shape: "gains: expected every per-joint gain with n entries, ...").
  std::uint64_t sendGains(const GainSet& gains, double ramp_time = -1.0);
  // Publishes a blend value in [0, 1] between the controller's blend profiles.
  std::uint64_t sendBlend(double blend, double ramp_time = -1.0);
  // Asks for a smooth stop where the arm is (an active goal becomes preempted; a reference source in use
  // is detached and the arm hands back to the follower).
  std::uint64_t requestStop();
  // Attaches `source` (nullptr: detaches it) from the start of the loop's next cycle; returns the sequence
  // number that ArmFeedback::reference_source_seq reports once the loop adopted it. The source must stay
  // alive while the loop may call it: until feedback shows a later change adopted, or
  // reference_source_active == false, or the loop is not running. Wait-free; may be called before the
  // loop starts (the source then takes over in the first cycle, from the held measured position).
  std::uint64_t setReferenceSource(ReferenceSource* source);
  // Collision monitoring (see "Collision" above). Each is refused — ok = false, a reason naming the arm and
  // the value, nothing sent — when the controller has no collision monitoring (options.collision.enabled
  // false), or the value is invalid: ramp_time NaN or ±∞ (< 0 means the controller's default), scale not in
  // (0, ∞] (NaN, 0, negative). Otherwise the loop applies it in its next cycle, in sequence order with the
  // other commands; `seq_out` receives the sequence number (ArmFeedback::collision_reset_seq /
  // contact_scale_seq report it once applied). A reset with nothing latched is harmless.
  Validation sendCollisionReset(double ramp_time = -1.0, std::uint64_t* seq_out = nullptr);
  Validation sendContactScale(double scale, std::uint64_t* seq_out = nullptr);
  bool collisionMonitoring() const { return controller_->collisionMonitor() != nullptr; }
  // The latest feedback the loop published; returns false if there was nothing new since the last call.
  // Single consumer.
  bool pollFeedback(ArmFeedback& out);

  // Set-up check of an initial position the caller knows before the loop starts (a simulator's start
  // configuration, a node parameter): throws RuntimeError naming the arm, the joint, the value and the
  // limits when q has the wrong size, a non-finite entry or an entry outside the position limits (see
  // ArmRuntimeOptions::initial_position_tolerance). The loop applies the same rule in begin().
  void checkInitialPosition(const Eigen::VectorXd& q) const;

  // ---- Real-time safe: called by the loop ----
  // First cycle: hold the measured position from t, start the controller from the measured state.
  // Refuses (returns false, changes nothing, refusal() says why) when that position is not finite or lies
  // outside the position limits: holding it would seed the follower with NaN or push the joint into its
  // stop. The loop then ends without writing a command (StopReason::kInitialStateRefused).
  bool begin(const JointState& state, double t);
  // Why the last begin() refused ("" when it did not). Loop thread, or once the loop has ended.
  const char* refusal() const { return refusal_; }
  // One cycle: adopt a reference-source change, apply pending commands, sample the follower at t and check
  // tolerances (or ask the reference source, or run the hand-back stop), update the controller.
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
  const CollisionResetCommand& receivedCollisionReset() const { return collision_reset_.current(); }
  const ContactScaleCommand& receivedContactScale() const { return contact_scale_.current(); }
  const ArmFeedback& status() const { return status_; }
  // The follower's goal result, or the abort a collision made of it (see "Collision").
  const GoalResult& goalResult() const;
  // Why the last motion command (trajectory, setpoint) or gain set was refused in the loop: the runtime's
  // reason (a collision is latched; "gains refused: <CompliantController::lastGainRefusal()>") or the
  // follower's (TrajectoryFollower::lastRejection()).
  const char* lastRejection() const { return runtime_refused_ ? motion_refusal_ : follower_.lastRejection(); }
  // The source driving the arm (nullptr: the follower or the hand-back stop).
  const ReferenceSource* referenceSource() const { return source_; }
  bool handingBack() const { return handing_back_; }
  // Wall time [s] the controller's update() took in the last step() (instrumentation; CLOCK_MONOTONIC).
  double lastControllerSeconds() const { return controller_seconds_; }

 private:
  // What the loop takes from the channels in one cycle: at most one command of each kind.
  enum class CommandKind : int { kTrajectory, kSetpoint, kStop, kGains, kBlend, kCollisionReset, kContactScale };
  static constexpr int kCommandKinds = 7;
  struct PendingCommand {
    std::uint64_t seq;
    CommandKind kind;
  };

  // ---- Channels, loop side (arm_channels.cpp) ----
  // Returns last cycle's trajectory buffer to the pool, takes the newest ready trajectory (older ones taken
  // with it are superseded) and fetches every mailbox holding something new — trajectories and setpoints
  // only when !motion_waits. Writes them into `out` in sequence order; returns how many.
  int takePending(bool motion_waits, PendingCommand (&out)[kCommandKinds]);

  // ---- The cycle (arm_runtime.cpp) ----
  void applyCommands(const JointState& state, double t);
  // desired_ for this cycle: from the reference source, the hand-back stop or the follower (sampled, checked).
  void updateDesired(const JointState& state, double t);
  void noteMotion(CommandStatus s);
  void holdWithFollower(const Eigen::VectorXd& q, double t);

  // ---- Reference source and hand-back (arm_hand_back.cpp) ----
  void adoptSource(const JointState& state, double t);
  void handBack(const JointState& state, double t);
  // Writes the hand-back stop at loop time t into desired_; true once the stop has come to rest.
  bool sampleHandBack(double t);

  // ---- Collision ownership (arm_collision.cpp) ----
  // After the controller's update: latches a new event (and, if it takes the arm, onCollision), and drops a
  // collision's goal abort once the follower runs a later goal.
  void trackCollision(const JointState& state, double t, const ControlOutput& out);
  void onCollision(const JointState& state, double t, const CollisionEvent& event);
  // While a collision with a reaction is latched: refuses a motion command (kRejectedInvalid, with a reason).
  bool refuseMotionWhileCollided(const char* what);
  // A collision reset reached the loop: the controller clears its latch, the arm holds where it is.
  void applyCollisionReset(const JointState& state, double t, double ramp_time);

  // ---- Initial state (arm_initial_state.cpp) ----
  // False, with the reason in why[size], when q may not be the initial desired position.
  bool initialPositionAcceptable(const Eigen::Ref<const Eigen::VectorXd>& q, char* why, std::size_t size) const;

  std::string name_;
  double initial_tolerance_ = 0.0;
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
  LatestValue<ReferenceSourceCommand> source_cmd_;
  LatestValue<CollisionResetCommand> collision_reset_;
  LatestValue<ContactScaleCommand> contact_scale_;

  // Loop side.
  int held_ = TrajectoryPool::kNone;  // buffer applied this cycle, released in finishCycle()
  DesiredJointState desired_;
  ArmFeedback status_;
  ReferenceSource* source_ = nullptr;  // in use
  double source_t_ = 0.0;              // [s] loop time of the source's last output (desired_)
  bool handing_back_ = false;
  double hand_back_t0_ = 0.0;          // [s] the stop's polynomials start here
  std::vector<Polynomial> hand_back_;  // (n) stop to rest of each joint
  double controller_seconds_ = 0.0;
  bool collision_takes_arm_ = true;  // ArmRuntimeOptions::collision_takes_arm
  bool collision_latched_ = false;   // the controller latched an event, not yet reset
  bool collision_held_ = false;      // ... with reaction stop/float: it took the arm (until the reset)
  GoalResult collision_goal_;        // the goal a collision aborted, reported instead of the follower's preemption
  GoalHistory collision_ends_;       // aborts a collision made of the running and the queued trajectory, by id
  bool runtime_refused_ = false;     // the last motion command was refused here (motion_refusal_), not by the follower
  char motion_refusal_[192] = "";
  char refusal_[256] = "";  // fixed: written in the loop without allocating
};

}  // namespace compliant
