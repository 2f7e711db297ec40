#include "compliant/sim/scenario_targets.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace compliant {

namespace {
const Eigen::Matrix3d kMirror = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();  // reflection y → −y

void copyTarget(const JointTarget& in, DesiredJointState& out) {  // same sizes: no allocation
  out.q = in.q;
  out.dq = in.dq;
  out.ddq = in.ddq;
}
}  // namespace

void minimumJerk(double tau, double& s, double& ds, double& dds) {
  tau = std::clamp(tau, 0.0, 1.0);
  const double t2 = tau * tau, t3 = t2 * tau;
  s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
  ds = 30.0 * t2 * (1.0 - 2.0 * tau + t2);
  dds = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2);
}

// ---- WorldPoseTracker ----

CartesianFrontEndOptions WorldPoseTracker::defaultOptions() {
  // The front-end's own speed limits (0.25 m/s, 1 rad/s): no scenario path is faster, except the pin
  // routine's 3 mm step of z* at contact, which the limit spreads over 12 cycles instead of one.
  CartesianFrontEndOptions o;
  o.posture_gain = 10.0;  // [1/s]
  return o;
}

namespace {
CartesianFrontEndOptions deadbeat(CartesianFrontEndOptions o, double period) {
  o.pose_gain = 1.0 / period;
  return o;
}
}  // namespace

WorldPoseTracker::WorldPoseTracker(const RobotModel& model, double period, CartesianFrontEndOptions options)
    : front_end_(model, deadbeat(std::move(options), period)),
      base_(model.basePoseInRoot()),
      base_inv_(base_.inverse()),
      period_(period),
      step_(static_cast<Eigen::Index>(model.dof())) {}

void WorldPoseTracker::reset(const Eigen::VectorXd& q) { front_end_.reset(q); }

void WorldPoseTracker::track(const Eigen::Isometry3d& goal_world, DesiredJointState& out) {
  front_end_.setTarget(base_inv_ * goal_world);
  front_end_.step(period_, step_);
  copyTarget(step_, out);
}

// ---- JointWaypointSource ----

JointWaypointSource::JointWaypointSource(std::vector<JointWaypoint> waypoints, std::size_t n)
    : waypoints_(std::move(waypoints)),
      absolute_(waypoints_.size(), Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n))),
      q0_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n))) {}

void JointWaypointSource::begin(double t, const JointState&, const DesiredJointState& current) {
  t0_ = t;
  q0_ = current.q;
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    if (waypoints_[i].relative) {
      absolute_[i] = q0_ + waypoints_[i].q;
    } else {
      absolute_[i] = waypoints_[i].q;
    }
  }
}

void JointWaypointSource::reference(double t_loop, const JointState&, DesiredJointState& out) {
  const double t = t_loop - t0_;
  const Eigen::VectorXd* from = &q0_;
  double t_prev = 0.0;
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    if (t < waypoints_[i].t) {
      double s, ds, dds;
      const double T = waypoints_[i].t - t_prev;
      minimumJerk((t - t_prev) / T, s, ds, dds);
      out.q = *from + s * (absolute_[i] - *from);
      out.dq = (ds / T) * (absolute_[i] - *from);
      out.ddq = (dds / (T * T)) * (absolute_[i] - *from);
      return;
    }
    from = &absolute_[i];
    t_prev = waypoints_[i].t;
  }
  out.q = *from;  // after the last waypoint: hold it
  out.dq.setZero();
  out.ddq.setZero();
}

// ---- SineSource ----

SineSource::SineSource(const Eigen::VectorXd& amplitude, double frequency, double fade_in, double start)
    : amplitude_(amplitude),
      q0_(Eigen::VectorXd::Zero(amplitude.size())),
      frequency_(frequency),
      fade_in_(fade_in),
      start_(start) {}

void SineSource::begin(double t, const JointState&, const DesiredJointState& current) {
  t0_ = t;
  q0_ = current.q;
}

void SineSource::reference(double t_loop, const JointState&, DesiredJointState& out) {
  const double tt = t_loop - t0_ - start_;
  const double w = 2.0 * M_PI * frequency_;
  double f = 0, df = 0, ddf = 0;
  if (tt > 0) {
    if (fade_in_ > 0.0) {
      minimumJerk(tt / fade_in_, f, df, ddf);
      if (tt >= fade_in_) df = ddf = 0.0;
      df /= fade_in_;
      ddf /= fade_in_ * fade_in_;
    } else {
      f = 1.0;
    }
  }
  const double sn = std::sin(w * std::max(tt, 0.0)), cs = std::cos(w * std::max(tt, 0.0));
  out.q = q0_ + (f * sn) * amplitude_;
  out.dq = (df * sn + f * w * cs) * amplitude_;
  out.ddq = (ddf * sn + 2.0 * df * w * cs - f * w * w * sn) * amplitude_;
}

// ---- CartesianWaypointSource ----

namespace {
CartesianFrontEndOptions withSpeedLimit(CartesianFrontEndOptions o, double max_linear_speed) {
  if (max_linear_speed > 0.0) o.max_linear_speed = max_linear_speed;
  return o;
}
}  // namespace

CartesianWaypointSource::CartesianWaypointSource(const RobotModel& model, double period,
                                                 std::vector<CartesianWaypoint> waypoints, double max_linear_speed)
    : tracker_(model, period, withSpeedLimit(WorldPoseTracker::defaultOptions(), max_linear_speed)),
      kin_(model),
      waypoints_(std::move(waypoints)) {}

void CartesianWaypointSource::begin(double t, const JointState&, const DesiredJointState& current) {
  t0_ = t;
  tracker_.reset(current.q);
  kin_.compute(current.q, KinematicsData::kPose);
  tool0_ = tracker_.base() * kin_.tipPose();
}

void CartesianWaypointSource::reference(double t_loop, const JointState&, DesiredJointState& out) {
  const double t = t_loop - t0_;
  Eigen::Vector3d off = waypoints_.back().offset, prev = Eigen::Vector3d::Zero();
  double t_prev = 0.0;
  for (const auto& w : waypoints_) {
    if (t < w.t) {
      double s, ds, dds;
      minimumJerk((t - t_prev) / (w.t - t_prev), s, ds, dds);
      off = prev + s * (w.offset - prev);
      break;
    }
    prev = w.offset;
    t_prev = w.t;
  }
  Eigen::Isometry3d goal = tool0_;
  goal.translation() += off;
  tracker_.track(goal, out);
}

// ---- MirrorSource ----

MirrorSource::MirrorSource(const RobotModel& model, double period, const RobotModel& leader_model,
                           const JointState* leader_state)
    : tracker_(model, period, WorldPoseTracker::defaultOptions()),
      kin_(model),
      leader_kin_(leader_model),
      leader_base_(leader_model.basePoseInRoot()),
      leader_(leader_state) {}

void MirrorSource::begin(double, const JointState&, const DesiredJointState& current) {
  tracker_.reset(current.q);
  kin_.compute(current.q, KinematicsData::kPose);
  tool0_ = tracker_.base() * kin_.tipPose();
  leader_kin_.compute(leader_->q, KinematicsData::kPose);
  leader0_ = leader_base_ * leader_kin_.tipPose();
}

void MirrorSource::reference(double, const JointState&, DesiredJointState& out) {
  leader_kin_.compute(leader_->q, KinematicsData::kPose);
  const Eigen::Isometry3d leader = leader_base_ * leader_kin_.tipPose();
  Eigen::Isometry3d goal = tool0_;
  goal.translation() += kMirror * (leader.translation() - leader0_.translation());
  const Eigen::Matrix3d dR = leader.linear() * leader0_.linear().transpose();
  goal.linear() = (kMirror * dR * kMirror) * tool0_.linear();
  tracker_.track(goal, out);
}

// ---- PinInsertionSource ----

PinInsertionSource::PinInsertionSource(const RobotModel& model, double period, const PinInsertionSpec& spec,
                                       double torque_sensor_sign, const Eigen::Vector3d& estimated_hole_top,
                                       const Eigen::Vector3d& tip_in_tool)
    : tracker_(model, period, WorldPoseTracker::defaultOptions()),
      kin_(model),
      spec_(spec),
      force_(model.dof(), torque_sensor_sign, spec.force_filter_hz),
      search_(spec),
      est_hole_(estimated_hole_top),
      tip_in_tool_(tip_in_tool) {}

void PinInsertionSource::begin(double t, const JointState&, const DesiredJointState& current) {
  t0_ = t_prev_ = t;
  tracker_.reset(current.q);
  kin_.compute(current.q, KinematicsData::kPose);
  tool0_ = tracker_.base() * kin_.tipPose();
  start_tip_ = tool0_ * tip_in_tool_;
  tip_des_ = start_tip_;
  phase_ = kApproach;
  phase_t0_ = t;
  force_.reset();
  search_.reset();
}

void PinInsertionSource::reference(double t_loop, const JointState& measured, DesiredJointState& out) {
  const double dt = t_loop - t_prev_;
  t_prev_ = t_loop;
  const double t = t_loop - t0_;
  // What the robot measures: the tip from FK(q), the contact force from the joint torques.
  kin_.compute(measured.q, KinematicsData::kAll);
  const Eigen::Isometry3d tool = tracker_.base() * kin_.tipPose();
  const Eigen::Vector3d tip = tool * tip_in_tool_;
  force_.update(kin_, tracker_.base().linear(), measured.tau_J, dt);

  const PinInsertionSpec& p = spec_;
  const Eigen::Vector3d hover = est_hole_ + Eigen::Vector3d(0, 0, p.hover_mm * 1e-3);
  switch (phase_) {
    case kApproach: {
      double s, ds, dds;
      minimumJerk(t / p.approach_time, s, ds, dds);
      tip_des_ = start_tip_ + s * (hover - start_tip_);
      if (t >= p.approach_time) {
        phase_ = kSettle;
        phase_t0_ = t;
      }
      break;
    }
    case kSettle:
      tip_des_ = hover;
      if (t - phase_t0_ >= p.settle_time) {
        force_.tare();
        search_.start(est_hole_, tip_des_, t);
        phase_ = kDescend;
      }
      break;
    default:
      search_.update(t, dt, tip, force_.z(), tip_des_);
      phase_ = static_cast<Phase>(kDescend + search_.step());
      break;
  }
  goal_.linear() = tool0_.linear();
  goal_.translation() = tip_des_ - goal_.linear() * tip_in_tool_;
  tracker_.track(goal_, out);
}

// ---- PoseTargetSource ----

PoseTargetSource::PoseTargetSource(const RobotModel& model, double period)
    : tracker_(model, period, WorldPoseTracker::defaultOptions()),
      kin_(model),
      target_(Eigen::Isometry3d::Identity()) {}

void PoseTargetSource::begin(double, const JointState&, const DesiredJointState& current) {
  tracker_.reset(current.q);
  kin_.compute(current.q, KinematicsData::kPose);
  goal_ = tracker_.base() * kin_.tipPose();  // hold until a target arrives (one usually waits already)
  if (target_.fetch()) goal_ = target_.current();
}

void PoseTargetSource::reference(double, const JointState&, DesiredJointState& out) {
  if (target_.fetch()) goal_ = target_.current();
  tracker_.track(goal_, out);
}

}  // namespace compliant
