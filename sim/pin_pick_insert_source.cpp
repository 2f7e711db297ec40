#include "compliant/sim/pin_pick_insert_source.hpp"

#include <algorithm>

namespace compliant {

namespace {
const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();  // world
// A minimum-jerk segment is no shorter than this [s], so a near-zero move is not a step.
constexpr double kMinSegment = 0.5;
}  // namespace

PinPickInsertSource::PinPickInsertSource(const RobotModel& model, double period, const PinInsertionSpec& insertion,
                                         const PinPickSpec& pick, double torque_sensor_sign,
                                         const Eigen::Vector3d& estimated_pin,
                                         const Eigen::Vector3d& estimated_hole_top, double tip_in_pin)
    : tracker_(model, period, WorldPoseTracker::defaultOptions()),
      kin_(model),
      insertion_(insertion),
      pick_(pick),
      force_(model.dof(), torque_sensor_sign, insertion.force_filter_hz),
      search_(insertion),
      est_pin_(estimated_pin),
      est_hole_(estimated_hole_top),
      // The planned grasp: the pin along the tool's z, its head's top face grasp_depth below the tool frame.
      tip_in_tool_(0.0, 0.0, pick.grasp_depth_mm * 1e-3 + tip_in_pin) {}

bool PinPickInsertSource::contactExpected() const {
  return (phase_ >= kToGrasp && phase_ <= kLift) || (phase_ >= kDescend && phase_ != kDone);
}

void PinPickInsertSource::enter(Phase p, double t) {
  phase_ = p;
  phase_t0_ = t;
}

void PinPickInsertSource::moveTo(Phase next, const Eigen::Vector3d& to, double v, double t) {
  from_ = tip_des_;
  to_ = to;
  segment_T_ = std::max(kMinSegment, 1.875 * (to - from_).norm() / v);
  enter(next, t);
}

void PinPickInsertSource::begin(double t, const JointState&, const DesiredJointState& current) {
  t0_ = t_prev_ = t;
  tracker_.reset(current.q);
  kin_.compute(current.q, KinematicsData::kPose);
  tool0_ = tracker_.base() * kin_.tipPose();
  tip_des_ = from_ = to_ = tool0_ * tip_in_tool_;
  t_lift_ = -1.0;
  failed_ = false;
  force_.reset();
  search_.reset();
  gripper_ = pick_.open_mm * 1e-3;
  enter(kOpen, 0.0);
}

void PinPickInsertSource::reference(double t_loop, const JointState& measured, DesiredJointState& out) {
  const double dt = t_loop - t_prev_;
  t_prev_ = t_loop;
  const double t = t_loop - t0_;
  kin_.compute(measured.q, KinematicsData::kAll);
  tip_ = (tracker_.base() * kin_.tipPose()) * tip_in_tool_;  // believed: FK and the grasp
  const Eigen::Vector3d& tip = tip_;
  force_.update(kin_, tracker_.base().linear(), measured.tau_J, dt);

  const PinPickSpec& k = pick_;
  const Eigen::Vector3d grasp = est_pin_ - (tip_in_tool_.z() - k.grasp_depth_mm * 1e-3) * kUp;  // tip at the grasp
  const Eigen::Vector3d hover = est_hole_ + insertion_.hover_mm * 1e-3 * kUp;
  const double elapsed = t - phase_t0_;
  double s = 1.0, ds, dds;
  if (phase_ <= kToHover || phase_ == kRetract) minimumJerk(elapsed / segment_T_, s, ds, dds);
  const bool arrived = elapsed >= segment_T_;
  switch (phase_) {
    case kOpen:
      if (elapsed >= k.open_time) moveTo(kApproach, grasp + k.pregrasp_mm * 1e-3 * kUp, k.speed, t);
      break;
    case kApproach:
    case kToGrasp:
    case kLift:
    case kCarry:
    case kToHover:
    case kRetract:
      tip_des_ = from_ + s * (to_ - from_);
      if (!arrived) break;
      if (phase_ == kApproach) {
        moveTo(kToGrasp, grasp, k.slow_speed, t);
      } else if (phase_ == kToGrasp) {
        gripper_ = 0.0;  // close: the driver closes until the pads squeeze with its force limit
        enter(kClose, t);
      } else if (phase_ == kLift) {
        moveTo(kCarry, hover + k.above_hole_mm * 1e-3 * kUp, k.speed, t);
      } else if (phase_ == kCarry) {
        moveTo(kToHover, hover, k.slow_speed, t);
      } else if (phase_ == kToHover) {
        enter(kSettle, t);
      } else {
        enter(kDone, t);
      }
      break;
    case kClose:
      if (elapsed >= k.grip_time) {
        t_lift_ = t_loop;
        moveTo(kLift, grasp + k.lift_mm * 1e-3 * kUp, k.slow_speed, t);
      }
      break;
    case kSettle:
      tip_des_ = hover;
      if (elapsed >= insertion_.settle_time) {
        force_.tare();  // in free air, the pin's weight included
        search_.start(est_hole_, tip_des_, t);
        enter(kDescend, t);
      }
      break;
    case kDescend:
    case kSearch:
    case kInsert:
    case kHoldIn:
    case kFailed: {
      search_.update(t, dt, tip, force_.z(), tip_des_);
      const Phase p = static_cast<Phase>(kDescend + search_.step());
      if (p != phase_) enter(p, t);
      const bool held = phase_ == kHoldIn && t - phase_t0_ >= insertion_.hold_time;
      failed_ = phase_ == kFailed;
      if (held || failed_) {
        gripper_ = k.open_mm * 1e-3;
        enter(kRelease, t);
      }
      break;
    }
    case kRelease:
      if (elapsed >= k.release_time) moveTo(kRetract, tip_des_ + k.retract_mm * 1e-3 * kUp, k.slow_speed, t);
      break;
    case kDone: break;
  }
  goal_.linear() = tool0_.linear();
  goal_.translation() = tip_des_ - goal_.linear() * tip_in_tool_;
  tracker_.track(goal_, out);
}

}  // namespace compliant
