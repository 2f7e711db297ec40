// TorqueLimiter: the last stage before a command leaves, in the order libfranka uses —
// saturate each joint to its torque limit, limit the change per cycle (torque rate), then check that
// every entry is finite. Real-time safe.
#pragma once

#include <Eigen/Core>

namespace compliant {

struct LimiterReport {
  bool saturated = false;     // at least one joint hit its torque limit
  bool rate_limited = false;  // at least one joint hit the rate limit
};

class TorqueLimiter {
 public:
  // torque_limit: |τ| bound (n) [N·m]; rate_limit: |dτ/dt| bound [N·m/s] (infinity = off). The change
  // per command is at most rate_limit · min(dt, nominal_period) [N·m].
  TorqueLimiter(const Eigen::VectorXd& torque_limit, double rate_limit, double nominal_period);

  // Restarts the rate limiter from `previous` (the command in force when the controller starts).
  void reset(const Eigen::VectorXd& previous);
  // Limits `tau` in place over period dt [s]. `tau` must be finite (the controller checks first).
  LimiterReport apply(Eigen::VectorXd& tau, double dt);

  const Eigen::VectorXd& torqueLimit() const { return torque_limit_; }

 private:
  Eigen::VectorXd torque_limit_;
  double rate_limit_;
  double nominal_period_;
  Eigen::VectorXd previous_;
};

}  // namespace compliant
