#include "compliant/runtime/mock_hardware.hpp"

#include "compliant/core/error.hpp"

#include <stdexcept>
#include <string>

#include "compliant/runtime/realtime.hpp"

namespace compliant {

const char* toString(ClockKind kind) {
  switch (kind) {
    case ClockKind::kSimulated: return "simulated";
    case ClockKind::kWall: return "wall";
  }
  return "unknown";
}

namespace {
Eigen::VectorXd orDefault(const Eigen::VectorXd& v, Eigen::Index n, double fill, const std::string& what) {
  if (v.size() == 0) return Eigen::VectorXd::Constant(n, fill);
  if (v.size() != n) {
    throw InvalidArgument("MockHardware: " + what + ": expected " + std::to_string(n) + " values, got " +
                          std::to_string(v.size()));
  }
  return v;
}
}  // namespace

MockHardware::MockHardware(std::vector<MockArmConfig> arms, ClockKind clock)
    : clock_(clock), wall_origin_(monotonicSeconds()) {
  for (const auto& a : arms) {
    const auto n = static_cast<Eigen::Index>(a.description.joint_names.size());
    const std::string prefix = "arm '" + a.description.name + "' ";
    Arm arm;
    arm.q = orDefault(a.q0, n, 0.0, prefix + "q0");
    arm.inertia = orDefault(a.inertia, n, 1.0, prefix + "inertia");
    arm.damping = orDefault(a.damping, n, 0.0, prefix + "damping");
    if ((arm.inertia.array() <= 0.0).any()) throw InvalidArgument("MockHardware: " + prefix + "inertia must be > 0");
    arm.dq = arm.tau = Eigen::VectorXd::Zero(n);
    descriptions_.push_back(a.description);
    arms_.push_back(std::move(arm));
  }
}

bool MockHardware::read(std::vector<JointState>& states) {
  reads_.fetch_add(1, std::memory_order_relaxed);
  if (fail_reads_.load(std::memory_order_relaxed) || states.size() != arms_.size()) return false;
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    const Arm& a = arms_[i];
    JointState& s = states[i];
    if (s.q.size() != a.q.size() || s.dq.size() != a.q.size() || s.tau_J.size() != a.q.size()) return false;
    s.q = a.q;
    s.dq = a.dq;
    s.tau_J = a.tau;
  }
  return true;
}

bool MockHardware::write(const std::vector<Eigen::VectorXd>& torques) {
  writes_.fetch_add(1, std::memory_order_relaxed);
  if (torques.size() != arms_.size()) return false;
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    if (torques[i].size() != arms_[i].tau.size()) return false;
  }
  for (std::size_t i = 0; i < arms_.size(); ++i) arms_[i].tau = torques[i];
  return true;
}

double MockHardware::time() const {
  return clock_ == ClockKind::kSimulated ? sim_time_ : monotonicSeconds() - wall_origin_;
}

void MockHardware::advance(double dt) {
  if (!(dt > 0.0)) return;
  for (Arm& a : arms_) {
    a.dq.array() += dt * (a.tau.array() - a.damping.array() * a.dq.array()) / a.inertia.array();
    a.q += dt * a.dq;
  }
  sim_time_ += dt;
}

}  // namespace compliant
