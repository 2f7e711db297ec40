// MockHardware: a stand-in plant for unit tests and benchmarks. Each arm is a set of decoupled joints,
//     B·q̈ = τ − d·q̇        (no gravity, no coupling, no friction unless d > 0)
// integrated with semi-implicit Euler over each advance(dt). The torque sensor reads the last command
// (τ_J = τ, sign +1). On ClockKind::kSimulated the clock is the integrated time; on kWall it is
// CLOCK_MONOTONIC since construction, and advance(dt) still integrates one period of physics.
#pragma once

#include "compliant/core/error.hpp"

#include <atomic>
#include <cstdint>
#include <vector>

#include "compliant/runtime/hardware_interface.hpp"

namespace compliant {

struct MockArmConfig {
  ArmDescription description;
  Eigen::VectorXd q0;       // initial position (n) [rad]; empty = zeros
  Eigen::VectorXd inertia;  // B (n) [kg·m²]; empty = ones
  Eigen::VectorXd damping;  // d (n) [N·m·s/rad]; empty = zeros
};

class MockHardware final : public HardwareInterface {
 public:
  // ---- Non-real-time ----
  // Throws InvalidArgument when a vector's size differs from the arm's joint count or an inertia
  // is not positive.
  MockHardware(std::vector<MockArmConfig> arms, ClockKind clock = ClockKind::kSimulated);

  const std::vector<ArmDescription>& arms() const override { return descriptions_; }
  ClockKind clockKind() const override { return clock_; }

  // ---- Real-time safe ----
  bool read(std::vector<JointState>& states) override;
  bool write(const std::vector<Eigen::VectorXd>& torques) override;
  double time() const override;
  void advance(double dt) override;

  // ---- Test hooks (any thread) ----
  void failReads(bool fail) { fail_reads_.store(fail, std::memory_order_relaxed); }
  std::uint64_t reads() const { return reads_.load(std::memory_order_relaxed); }
  std::uint64_t writes() const { return writes_.load(std::memory_order_relaxed); }
  // Only while the loop is not running:
  const Eigen::VectorXd& position(std::size_t arm) const { return arms_[arm].q; }
  const Eigen::VectorXd& velocity(std::size_t arm) const { return arms_[arm].dq; }
  const Eigen::VectorXd& lastTorque(std::size_t arm) const { return arms_[arm].tau; }
  void setPosition(std::size_t arm, const Eigen::VectorXd& q) { arms_[arm].q = q; }

 private:
  struct Arm {
    Eigen::VectorXd q, dq, tau, inertia, damping;  // (n) each
  };
  std::vector<ArmDescription> descriptions_;
  std::vector<Arm> arms_;
  ClockKind clock_;
  double sim_time_ = 0.0;     // [s]
  double wall_origin_ = 0.0;  // [s] CLOCK_MONOTONIC at construction
  std::atomic<bool> fail_reads_{false};
  std::atomic<std::uint64_t> reads_{0}, writes_{0};
};

}  // namespace compliant
