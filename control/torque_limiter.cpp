#include "compliant/control/torque_limiter.hpp"

#include <algorithm>
#include <cmath>

namespace compliant {

TorqueLimiter::TorqueLimiter(const Eigen::VectorXd& torque_limit, double rate_limit, double nominal_period)
    : torque_limit_(torque_limit),
      rate_limit_(rate_limit),
      nominal_period_(nominal_period),
      previous_(Eigen::VectorXd::Zero(torque_limit.size())) {}

void TorqueLimiter::reset(const Eigen::VectorXd& previous) {
  previous_ = previous.cwiseMin(torque_limit_).cwiseMax(-torque_limit_);
}

LimiterReport TorqueLimiter::apply(Eigen::VectorXd& tau, double dt) {
  LimiterReport report;
  // A long gap between two commands does not license a large step: bound the change per command.
  const double max_step = std::isfinite(rate_limit_) ? rate_limit_ * std::min(dt, nominal_period_) : HUGE_VAL;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    double value = tau[i];
    if (std::abs(value) > torque_limit_[i]) {
      value = std::copysign(torque_limit_[i], value);
      report.saturated = true;
    }
    const double step = value - previous_[i];
    if (std::abs(step) > max_step) {
      value = previous_[i] + std::copysign(max_step, step);
      report.rate_limited = true;
    }
    tau[i] = value;
    previous_[i] = value;
  }
  return report;
}

}  // namespace compliant
