#include "compliant/sim/hole_search.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace compliant {

ContactForceEstimate::ContactForceEstimate(std::size_t dof, double torque_sensor_sign, double filter_hz)
    : sensor_sign_(torque_sensor_sign),
      filter_hz_(filter_hz),
      w_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof))) {}

void ContactForceEstimate::update(const KinematicsData& kin, const Eigen::Matrix3d& base_rotation,
                                  const Eigen::VectorXd& tau_J, double dt) {
  const Jacobian& J = kin.jacobian();
  w_ = kin.gravityTorque() - sensor_sign_ * tau_J;
  A_.noalias() = J * J.transpose();
  A_.diagonal().array() += 1e-4;
  w6_.noalias() = J * w_;
  const Eigen::Matrix<double, 6, 1> F = A_.ldlt().solve(w6_);
  const double fz = (base_rotation * F.head<3>()).z();
  const double alpha = dt / (dt + 1.0 / (2.0 * M_PI * filter_hz_));
  f_filt_ += alpha * (fz - f_filt_);
}

void HoleSearch::enter(Step s, double t, const Eigen::Vector3d& tip_des) {
  step_ = s;
  step_t0_ = t;
  from_ = tip_des;
}

void HoleSearch::start(const Eigen::Vector3d& estimated_hole_top, const Eigen::Vector3d& tip_des, double t) {
  est_hole_ = estimated_hole_top;
  z_contact_ = 0.0;
  searched_ = false;
  enter(kDescend, t, tip_des);
}

void HoleSearch::update(double t, double dt, const Eigen::Vector3d& tip, double force_z, Eigen::Vector3d& tip_des) {
  const PinInsertionSpec& p = spec_;
  const double elapsed = t - step_t0_;
  const double v = p.descend_speed_mm_s * 1e-3;
  switch (step_) {
    case kDescend:
      tip_des.z() -= v * dt;
      if (std::abs(force_z) > p.force_threshold_n) {
        z_contact_ = tip.z();
        enter(kSearch, t, tip_des);
        tip_des.z() = z_contact_ - p.press_mm * 1e-3;
        from_ = tip_des;
      } else if (tip.z() < est_hole_.z() - p.success_depth_mm * 1e-3) {
        z_contact_ = est_hole_.z();  // slid in along the chamfer without reaching the threshold
        enter(kInsert, t, tip_des);
      }
      break;
    case kSearch: {
      if (tip.z() < z_contact_ - p.entry_drop_mm * 1e-3) {
        tip_des.x() = tip.x();
        tip_des.y() = tip.y();
        enter(kInsert, t, tip_des);
        break;
      }
      if (elapsed < 0.3) break;  // let the press force settle before judging
      searched_ = true;
      const double ts = elapsed - 0.3;
      // After the last step the reference dwells there for kSearchDwell: the tip lags its reference (the task
      // spring against friction) and may reach the hole, and drop in, only then.
      constexpr double kSearchDwell = 0.5;  // [s]
      const int k = std::min(static_cast<int>(ts / p.spiral_step_time), p.spiral_steps - 1);
      if (ts >= p.spiral_steps * p.spiral_step_time + kSearchDwell) {
        enter(kFailed, t, tip_des);
        break;
      }
      auto point = [&](int i) {
        const double th = i * p.spiral_step_deg * M_PI / 180.0;
        const double r = p.spiral_r0_mm * 1e-3 * std::exp(p.spiral_growth * th);
        return Eigen::Vector2d(est_hole_.x() + r * std::cos(th), est_hole_.y() + r * std::sin(th));
      };
      const double frac = std::min(1.0, (ts - k * p.spiral_step_time) / p.spiral_step_time);
      const Eigen::Vector2d a0 = (k == 0) ? Eigen::Vector2d(from_.x(), from_.y()) : point(k - 1);
      const Eigen::Vector2d xy = a0 + frac * (point(k) - a0);
      tip_des.x() = xy.x();
      tip_des.y() = xy.y();
      break;
    }
    case kInsert:
      tip_des.z() = std::max(tip_des.z() - v * dt, z_contact_ - p.insert_depth_mm * 1e-3);
      if (tip_des.z() <= z_contact_ - p.insert_depth_mm * 1e-3 + 1e-9) enter(kHoldIn, t, tip_des);
      break;
    case kHoldIn:
    case kFailed: break;
  }
}

}  // namespace compliant
