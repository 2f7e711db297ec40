// The RAMP insertion steps from the hover point on, shared by the scenarios' two pin routines
// (PinInsertionSource: the pin already in the gripper; PinPickInsertSource: picked from its fixture first):
//   ContactForceEstimate  the contact force as the paper's robot estimates it, from the joint torques
//   HoleSearch            descend until that force exceeds a threshold, spiral search, insert, hold
// Both are real-time safe after construction (fixed-size scratch, sized for the arm at construction).
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "compliant/model/kinematics.hpp"
#include "compliant/sim/scenario.hpp"

namespace compliant {

// Quasi-static, world-aligned, low-passed (the paper's estimate), tared in free air before contact:
//     Jᵀ F_ext = g(q) − τ_link  →  F̂ = (J Jᵀ + λ²I)⁻¹ J (g − τ_link),   F̂z low-passed at filter_hz.
class ContactForceEstimate {
 public:
  // `torque_sensor_sign` maps τ_J to the link-side torque (the controller's option of the same name).
  ContactForceEstimate(std::size_t dof, double torque_sensor_sign, double filter_hz);
  void reset() { f_filt_ = f_tare_ = 0.0; }
  // One cycle of dt [s]; `kin` computed (kAll) at the measured q, `base_rotation` the arm base in the world.
  void update(const KinematicsData& kin, const Eigen::Matrix3d& base_rotation, const Eigen::VectorXd& tau_J, double dt);
  // Zero the estimate here, as a robot program does before contact: torque-sensor offsets and the gravity
  // model's error (an unmodelled payload too) make it read several newtons with nothing touching.
  void tare() { f_tare_ = f_filt_; }
  double z() const { return f_filt_ - f_tare_; }  // F̂z, world, low-passed, tared [N]

 private:
  double sensor_sign_, filter_hz_;
  double f_filt_ = 0.0, f_tare_ = 0.0;  // [N]
  Eigen::Matrix<double, 6, 6> A_ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> w6_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::VectorXd w_;
};

// From the hover point above the estimated hole top: step the tip down at descend_speed until |F̂z| exceeds
// force_threshold (contact: z* goes press_mm below the contact height), search along the spiral around the
// estimate until the tip drops entry_drop_mm below the contact height, then insert (z* down to insert_depth_mm
// below it) and hold; a spiral that ends without a drop is a failure. Times are the routine's own [s].
class HoleSearch {
 public:
  enum Step : int { kDescend = 0, kSearch, kInsert, kHoldIn, kFailed };

  explicit HoleSearch(const PinInsertionSpec& spec) : spec_(spec) {}
  void reset() { start(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0); }  // not begun: no contact, no search
  // Begins the descent at time t with the tip's reference `tip_des` (world [m]) at the hover point.
  void start(const Eigen::Vector3d& estimated_hole_top, const Eigen::Vector3d& tip_des, double t);
  // One cycle at time t, dt [s] after the last: the measured tip (world [m]) and the tared F̂z [N] move the
  // tip's reference `tip_des` (world [m]).
  void update(double t, double dt, const Eigen::Vector3d& tip, double force_z, Eigen::Vector3d& tip_des);

  Step step() const { return step_; }
  bool searched() const { return searched_; }
  double contactHeight() const { return z_contact_; }  // tip z at contact, world [m]

 private:
  void enter(Step s, double t, const Eigen::Vector3d& tip_des);

  PinInsertionSpec spec_;
  Eigen::Vector3d est_hole_ = Eigen::Vector3d::Zero(), from_ = Eigen::Vector3d::Zero();
  Step step_ = kDescend;
  double step_t0_ = 0.0, z_contact_ = 0.0;
  bool searched_ = false;
};

}  // namespace compliant
