#include "compliant/control/friction_observer.hpp"

#include <algorithm>
#include <cmath>

#include "compliant/core/angles.hpp"

namespace compliant {

FrictionObserver::FrictionObserver(const Eigen::VectorXd& rotor_inertia, const std::vector<bool>& continuous,
                                   double window, double integral_clamp, double nominal_dt, bool rest_hold)
    : rotor_inertia_(rotor_inertia),
      continuous_(continuous),
      rest_hold_(rest_hold),
      rest_time_(Eigen::VectorXd::Zero(rotor_inertia.size())),
      hold_anchor_(rest_time_),
      hold_torque_(rest_time_),
      bias_(rest_time_),
      tare_(rest_time_),
      hold_anchor_valid_(static_cast<std::size_t>(rotor_inertia.size()), false),
      integral_clamp_(integral_clamp),
      integral_(rotor_inertia.size(), window, nominal_dt),
      theta_n_(Eigen::VectorXd::Zero(rotor_inertia.size())),
      dtheta_n_(theta_n_),
      error_(theta_n_),
      clamped_integral_(theta_n_),
      tau_f_(theta_n_) {}

void FrictionObserver::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  theta_n_ = q;
  dtheta_n_ = dq;
  error_.setZero();
  tau_f_.setZero();
  clamped_integral_.setZero();
  integral_.reset();
  rest_time_.setZero();
  std::fill(hold_anchor_valid_.begin(), hold_anchor_valid_.end(), false);
}

void FrictionObserver::integrate(const Eigen::VectorXd& u, const Eigen::VectorXd& tau_link, double dt) {
  if (rest_hold_) {
    dtheta_n_.array() += dt * (u - tau_link + tare_).array() / rotor_inertia_.array();
  } else {
    dtheta_n_.array() += dt * (u - tau_link).array() / rotor_inertia_.array();
  }
  theta_n_ += dt * dtheta_n_;
  if (rest_hold_) updateRestHold(u, dt);
}

void FrictionObserver::updateRestHold(const Eigen::VectorXd& u, double dt) {
  for (Eigen::Index i = 0; i < theta_n_.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double speed = std::abs(dtheta_n_[i]);
    if (hold_anchor_valid_[k]) {
      double x = theta_n_[i] - hold_anchor_[i];
      if (continuous_[k]) x = wrapToPi(x);
      // Pushed, or the target moved: let go, keep the bias estimate.
      if (speed > kReleaseSpeed || std::abs(x) > kReleaseOffset || std::abs(u[i] - hold_torque_[i]) > kReleaseTorque) {
        hold_anchor_valid_[k] = false;
        rest_time_[i] = 0.0;
        tare_[i] = bias_[i];
        continue;
      }
      bias_[i] = std::clamp(bias_[i] - dt * rotor_inertia_[i] * kHoldIntegral * x, -kMaxTare, kMaxTare);
      tare_[i] = bias_[i] - kHoldStiffness * x;
      continue;
    }
    rest_time_[i] = speed < kRestSpeed ? rest_time_[i] + dt : 0.0;
    if (rest_time_[i] >= kRestTime) {  // at rest: hold the nominal motor where it is
      hold_anchor_valid_[k] = true;
      hold_anchor_[i] = theta_n_[i];
      hold_torque_[i] = u[i];
    }
  }
}

const Eigen::VectorXd& FrictionObserver::update(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                                const GainSet& gains, double dt) {
  error_ = theta_n_ - q;
  for (Eigen::Index i = 0; i < error_.size(); ++i) {
    if (!continuous_[static_cast<std::size_t>(i)]) continue;
    // Keep θn on the measured angle's branch, so that many turns never grow the numbers.
    error_[i] = wrapToPi(error_[i]);
    theta_n_[i] = q[i] + error_[i];
  }
  if (integral_clamp_ > 0.0) {  // a clamp of 0 holds the integral at 0: nothing to accumulate
    integral_.push(error_, dt);
    clamped_integral_ = integral_.value().cwiseMin(integral_clamp_).cwiseMax(-integral_clamp_);
  }
  tau_f_ = (rotor_inertia_.array() * gains.observer_gain.array() *
            ((dtheta_n_ - dq).array() + gains.observer_proportional.array() * error_.array() +
             gains.observer_integral.array() * clamped_integral_.array()))
               .matrix();
  return tau_f_;
}

}  // namespace compliant
