// FrictionObserver: the model-free friction observer of Kim, Beck, Ott, Albu-Schäffer (T-RO 2019), as used
// by Mitchell et al. 2025. A nominal, friction-free motor with the rotor inertia B is driven by the same
// motor torque as the real one,
//     B·θ̈n = u − τ_J          (u: motor torque without friction compensation, τ_J: link-side joint torque)
// and the torque that keeps the real motor on the nominal trajectory is the friction estimate
//     τ̂f = B·L·((θ̇n − θ̇) + L_p (θn − θ) + L_i ∫_{t−T}^{t} (θn − θ) dt),
// which the controller adds to its command (the paper writes τ_m = … − τ̂f with the opposite sign of τ̂f).
// The integral is a time integral over a sliding window T with a clamp (anti-windup); L_i = 0 is the PD
// observer. Real-time safe after construction.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "compliant/control/gains.hpp"
#include "compliant/control/sliding_window_integral.hpp"

namespace compliant {

class FrictionObserver {
 public:
  // rotor_inertia: B (n) [kg·m²]; continuous: per joint, whether its angle wraps (θn then follows the
  // measured angle's branch); window: T [s]; integral_clamp: bound on |∫(θn − θ)dt| [rad·s], 0 = no
  // integral term at all (the paper's code, whose clamp e_max stays 0, prior_art.md §1);
  // nominal_dt: expected period [s] (sizes the window buffer).
  FrictionObserver(const Eigen::VectorXd& rotor_inertia, const std::vector<bool>& continuous, double window,
                   double integral_clamp, double nominal_dt);

  // θn = q, θ̇n = dq, integral cleared: the observer starts with no error, so nothing jumps.
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& dq);

  // Advances the nominal motor over dt [s] under motor torque u (n) against link torque tau_link (n),
  // semi-implicit Euler with the real dt.
  void integrate(const Eigen::VectorXd& u, const Eigen::VectorXd& tau_link, double dt);

  // The friction compensation τ̂f (n) [N·m] for measured q, dq after integrate(); pushes θn − θ into the
  // window integral over dt.
  const Eigen::VectorXd& update(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const GainSet& gains, double dt);

  const Eigen::VectorXd& nominalPosition() const { return theta_n_; }
  const Eigen::VectorXd& nominalVelocity() const { return dtheta_n_; }
  const Eigen::VectorXd& compensation() const { return tau_f_; }
  const Eigen::VectorXd& rotorInertia() const { return rotor_inertia_; }
  const Eigen::VectorXd& integral() const { return clamped_integral_; }  // clamped ∫(θn − θ)dt [rad·s]

 private:
  Eigen::VectorXd rotor_inertia_;
  std::vector<bool> continuous_;
  double integral_clamp_;
  SlidingWindowIntegral integral_;
  Eigen::VectorXd theta_n_, dtheta_n_, error_, clamped_integral_, tau_f_;
};

}  // namespace compliant
