#include "compliant/control/momentum_observer.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "compliant/core/error.hpp"

namespace compliant {

MomentumObserver::MomentumObserver(const RobotModel& model, MomentumObserverOptions options)
    : options_(std::move(options)), dyn_(model) {
  const Eigen::Index n = static_cast<Eigen::Index>(model.dof());
  if (options_.gain.size() != n)
    throw InvalidArgument("momentum observer gain: expected " + std::to_string(n) + " entries (one per joint), got " +
                          std::to_string(options_.gain.size()));
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(options_.gain[i]) || options_.gain[i] <= 0.0)
      throw InvalidArgument("momentum observer gain[" + std::to_string(i) +
                            "]: expected a finite value > 0 [1/s], got " + std::to_string(options_.gain[i]));
  if (options_.torque_sensor_sign != 1.0 && options_.torque_sensor_sign != -1.0)
    throw InvalidArgument("momentum observer torque_sensor_sign: expected 1 or -1, got " +
                          std::to_string(options_.torque_sensor_sign));
  if (!std::isfinite(options_.wrench_damping) || options_.wrench_damping < 0.0)
    throw InvalidArgument("momentum observer wrench_damping: expected a finite value >= 0, got " +
                          std::to_string(options_.wrench_damping));
  if (!(options_.max_period > 0.0))
    throw InvalidArgument("momentum observer max_period: expected a value > 0 [s], got " +
                          std::to_string(options_.max_period));
  r_ = Eigen::VectorXd::Zero(n);
  p_prev_ = r_;
  beta_prev_ = r_;
  beta_ = r_;
  tau_scratch_ = r_;
}

void MomentumObserver::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  dyn_.compute(q, dq, DynamicsData::kGravity | DynamicsData::kMomentum);
  p_prev_ = dyn_.momentum();
  beta_prev_ = dyn_.coriolisTransposeTorque() - dyn_.gravityTorque();
  r_.setZero();
  wrench_.setZero();
  started_ = true;
}

bool MomentumObserver::inputsValid(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& tau_link,
                                   double dt) const {
  const Eigen::Index n = r_.size();
  if (q.size() != n || dq.size() != n || tau_link.size() != n) return false;
  if (!std::isfinite(dt) || dt <= 0.0) return false;
  return q.allFinite() && dq.allFinite() && tau_link.allFinite();
}

ObserverStatus MomentumObserver::update(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                        const Eigen::VectorXd& tau_link, double dt) {
  if (!inputsValid(q, dq, tau_link, dt)) return ObserverStatus::kRejected;
  if (!started_ || dt > options_.max_period) {
    // Nothing known about the period that ended: integrating across it would put its unknown torques in r.
    reset(q, dq);
    return ObserverStatus::kRestarted;
  }
  // p = M·q̇ and Cᵀq̇ share the velocity pass; M itself is not needed (p carries it).
  dyn_.compute(q, dq, DynamicsData::kGravity | DynamicsData::kMomentum);
  beta_ = dyn_.coriolisTransposeTorque() - dyn_.gravityTorque();
  for (Eigen::Index i = 0; i < r_.size(); ++i) {
    // τ_ext over the period as the momentum balance sees it: ṗ − τ_J − (Cᵀq̇ − g).
    const double seen = (dyn_.momentum()[i] - p_prev_[i]) / dt - tau_link[i] - 0.5 * (beta_[i] + beta_prev_[i]);
    const double a = std::exp(-options_.gain[i] * dt);
    r_[i] = a * r_[i] + (1.0 - a) * seen;
  }
  p_prev_ = dyn_.momentum();
  beta_prev_ = beta_;
  return ObserverStatus::kOk;
}

ObserverStatus MomentumObserver::update(const JointState& state, double dt) {
  if (state.tau_J.size() != r_.size()) return ObserverStatus::kRejected;
  tau_scratch_ = options_.torque_sensor_sign * state.tau_J;
  return update(state.q, state.dq, tau_scratch_, dt);
}

const Vector6d& MomentumObserver::estimateWrench(const Jacobian& J) {
  if (J.cols() != r_.size()) return wrench_;  // wrong shape: keep the last estimate rather than throw
  const double lambda2 = options_.wrench_damping * options_.wrench_damping;
  jjt_.noalias() = J.lazyProduct(J.transpose());  // coefficient-wise: no GEMM blocking buffer
  jjt_.diagonal().array() += lambda2;
  solver_.compute(jjt_);
  wrench_.noalias() = J * r_;
  wrench_ = solver_.solve(wrench_);
  return wrench_;
}

}  // namespace compliant
