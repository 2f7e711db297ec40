// What the loop hands to the ROS side every few cycles: one LoopSnapshot with the state of every arm,
// through a lock-free SPSC queue filled by the loop's cycle hook (SnapshotRecorder::hook, real-time safe:
// every slot is preallocated to the arms' sizes, filling one copies without allocating) and drained by
// the node's publisher thread (/joint_states, /<arm>/compliant_controller/state, action feedback).
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <vector>

#include "compliant/control/gains.hpp"
#include "compliant/runtime/arm_runtime.hpp"
#include "compliant/runtime/control_loop.hpp"
#include "compliant/runtime/spsc_queue.hpp"

namespace compliant::ros_bridge {

// One arm in one cycle. Vectors (n), the arm's joint order.
struct ArmSnapshot {
  Eigen::VectorXd q_d, dq_d, ddq_d;          // desired [rad, rad/s, rad/s²]
  Eigen::VectorXd q, dq;                     // measured [rad, rad/s]
  Eigen::VectorXd tau_J;                     // measured joint torque, robot sign convention [N·m]
  Eigen::VectorXd tau, tau_q, tau_x, tau_f;  // command and its parts [N·m]
  ArmFeedback status;                        // the arm's status as of this cycle (goal, mode, counters)
  ControlStatus control_status = ControlStatus::kOk;
  GainSet gains_target, gains_active;
  bool gains_ramping = false;
  char last_rejection[192] = {0};  // the follower's reason for the last refused command

  ArmSnapshot() = default;
  explicit ArmSnapshot(const GainSet& gains_shape);
};

struct LoopSnapshot {
  std::uint64_t cycle = 0;
  double t = 0.0;                 // [s] loop clock
  bool for_joint_states = false;  // taken on a /joint_states cycle
  bool for_state = false;         // taken on a controller-state cycle
  std::vector<ArmSnapshot> arms;
};

class SnapshotRecorder {
 public:
  // ---- Non-real-time ----
  // A snapshot every `joint_states_decimation`-th cycle and every `state_decimation`-th cycle (0 = never).
  SnapshotRecorder(const ControlLoop& loop, std::size_t joint_states_decimation, std::size_t state_decimation,
                   std::size_t capacity = 256);
  // Installs hook() on the loop (before it starts).
  void attach(ControlLoop& loop);

  // ---- Real-time safe (the loop's cycle hook) ----
  static void hook(void* self, const ControlLoop& loop, std::uint64_t cycle);

  // ---- Consumer side (one thread) ----
  SpscQueue<LoopSnapshot>& queue() { return queue_; }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  void record(const ControlLoop& loop, std::uint64_t cycle);

  std::size_t js_decimation_, state_decimation_;
  SpscQueue<LoopSnapshot> queue_;
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace compliant::ros_bridge
