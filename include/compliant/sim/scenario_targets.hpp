// The targets of a scenario as the runtime's ReferenceSources: each computes one arm's desired joint
// state inside the ControlLoop, every cycle, from the loop time and the measured state — the way an
// in-loop policy or a teleoperation front-end would drive a robot. The scenario runner attaches one per arm
// (an arm with target "hold" has none: its ArmRuntime's follower holds the measured start position).
//
//   JointWaypointSource      timed joint waypoints, minimum-jerk between them (q*, q̇*, q̈* analytic)
//   SineSource               q0 + f(t)·A·sin(2π f t), minimum-jerk fade-in f(t)
//   CartesianWaypointSource  timed tool-position offsets (world), minimum-jerk, through the Cartesian front-end
//   MirrorSource             another arm's measured tool motion mirrored through the platform's mid-plane y = 0
//   PinInsertionSource       the paper's pin insertion: approach, settle, descend until the force estimated
//                            from the joint torques exceeds a threshold, spiral search, insert, hold
//   PoseTargetSource         the latest tool pose (world) sent from outside the loop (a policy, Python)
// (PinPickInsertSource, the pin picked from its fixture first, has its own header: pin_pick_insert_source.hpp.)
//
// Cartesian targets go through trajectory/'s CartesianFrontEnd (damped least squares + null-space posture +
// joint velocity and position limits), wrapped by WorldPoseTracker for the world frame. Everything is sized
// at construction / begin(); reference() allocates nothing.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "compliant/core/joint_state.hpp"
#include "compliant/model/kinematics.hpp"
#include "compliant/runtime/arm_runtime.hpp"
#include "compliant/runtime/latest_value.hpp"
#include "compliant/sim/hole_search.hpp"
#include "compliant/sim/scenario.hpp"
#include "compliant/trajectory/cartesian_frontend.hpp"

namespace compliant {

// Minimum-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ clamped to [0, 1], with ds/dτ and d²s/dτ².
void minimumJerk(double tau, double& s, double& ds, double& dds);

// CartesianFrontEnd for tool poses given in the world frame (the model's root; Frank's arms are mounted
// sideways). One front-end step per cycle with pose_gain = 1 / period: the step is a full damped-least-squares
// Newton step, so a reachable target moving by less than the speed limits per cycle is met in that cycle
// (a per-cycle IK solve, warm-started from the last one), and the step's q̇ is the finite difference of
// the setpoint — the velocity feed-forward the controller gets. The posture pull (null space) keeps the
// redundant arm near its configuration at reset().
class WorldPoseTracker {
 public:
  // Non-real-time. `options.pose_gain` is overwritten with 1 / period.
  WorldPoseTracker(const RobotModel& model, double period, CartesianFrontEndOptions options);
  // Real-time safe.
  void reset(const Eigen::VectorXd& q);  // the setpoint starts at q
  // One cycle towards `goal_world`; writes q*, q̇* (q̈* = 0). An invalid pose keeps the previous goal.
  void track(const Eigen::Isometry3d& goal_world, DesiredJointState& out);
  const Eigen::Isometry3d& base() const { return base_; }  // base link in the world
  const CartesianFrontEnd& frontEnd() const { return front_end_; }

  // Options the scenarios use: the front-end's default speed limits, posture gain 10 /s.
  static CartesianFrontEndOptions defaultOptions();

 private:
  CartesianFrontEnd front_end_;
  Eigen::Isometry3d base_, base_inv_;
  double period_;
  JointTarget step_;
};

class JointWaypointSource final : public ReferenceSource {
 public:
  explicit JointWaypointSource(std::vector<JointWaypoint> waypoints, std::size_t n = 7);
  void begin(double t, const JointState& measured, const DesiredJointState& current) override;
  void reference(double t, const JointState& measured, DesiredJointState& out) override;

 private:
  std::vector<JointWaypoint> waypoints_;
  std::vector<Eigen::VectorXd> absolute_;  // waypoint positions, absolute (filled in begin)
  Eigen::VectorXd q0_;
  double t0_ = 0.0;
};

class SineSource final : public ReferenceSource {
 public:
  SineSource(const Eigen::VectorXd& amplitude, double frequency, double fade_in, double start);
  void begin(double t, const JointState& measured, const DesiredJointState& current) override;
  void reference(double t, const JointState& measured, DesiredJointState& out) override;

 private:
  Eigen::VectorXd amplitude_, q0_;
  double frequency_, fade_in_, start_, t0_ = 0.0;
};

class CartesianWaypointSource final : public ReferenceSource {
 public:
  // max_linear_speed [m/s] > 0 replaces the front-end's tool speed limit (WorldPoseTracker::defaultOptions).
  CartesianWaypointSource(const RobotModel& model, double period, std::vector<CartesianWaypoint> waypoints,
                          double max_linear_speed = -1.0);
  void begin(double t, const JointState& measured, const DesiredJointState& current) override;
  void reference(double t, const JointState& measured, DesiredJointState& out) override;

 private:
  WorldPoseTracker tracker_;
  KinematicsData kin_;
  std::vector<CartesianWaypoint> waypoints_;
  Eigen::Isometry3d tool0_ = Eigen::Isometry3d::Identity();
  double t0_ = 0.0;
};

// Follows the leader arm's measured tool motion (from its pose at begin()) reflected through y = 0: the
// offset p − p0 becomes diag(1, −1, 1)(p − p0), a rotation ΔR becomes M·ΔR·M. `leader_state` is the
// leader's measured state of the current cycle (ControlLoop::measuredState), read in reference().
class MirrorSource final : public ReferenceSource {
 public:
  MirrorSource(const RobotModel& model, double period, const RobotModel& leader_model, const JointState* leader_state);
  void begin(double t, const JointState& measured, const DesiredJointState& current) override;
  void reference(double t, const JointState& measured, DesiredJointState& out) override;

 private:
  WorldPoseTracker tracker_;
  KinematicsData kin_, leader_kin_;
  Eigen::Isometry3d leader_base_;
  const JointState* leader_;
  Eigen::Isometry3d tool0_ = Eigen::Isometry3d::Identity(), leader0_ = Eigen::Isometry3d::Identity();
};

// The pin-insertion routine of Mitchell et al. 2025 (RAMP), as the robot runs it: it knows its pin (tip
// in the tool frame), believes the hole is at `estimated_hole_top` (world), and senses only q and the
// joint torques (ContactForceEstimate); from the hover point on it runs HoleSearch (hole_search.hpp).
class PinInsertionSource final : public ReferenceSource {
 public:
  enum Phase : int { kApproach = 0, kSettle, kDescend, kSearch, kInsert, kHoldIn, kFailed };

  // `torque_sensor_sign` maps τ_J to the link-side torque (the controller's option of the same name).
  PinInsertionSource(const RobotModel& model, double period, const PinInsertionSpec& spec, double torque_sensor_sign,
                     const Eigen::Vector3d& estimated_hole_top, const Eigen::Vector3d& tip_in_tool);
  void begin(double t, const JointState& measured, const DesiredJointState& current) override;
  void reference(double t, const JointState& measured, DesiredJointState& out) override;

  // Inspection (loop thread, e.g. the recorder in the cycle hook).
  Phase phase() const { return phase_; }
  double forceEstimateZ() const { return force_.z(); }  // F̂z, world, low-passed, tared at the hover [N]
  bool searched() const { return search_.searched(); }
  double contactHeight() const { return search_.contactHeight(); }  // tip z at contact, world [m]
  const Eigen::Vector3d& tipDesired() const { return tip_des_; }

 private:
  WorldPoseTracker tracker_;
  KinematicsData kin_;
  PinInsertionSpec spec_;
  // F̂z, tared at the end of the hover in free air (torque-sensor offsets and the gravity-model error make
  // it read up to ~4 N with nothing touching on the realistic plant).
  ContactForceEstimate force_;
  HoleSearch search_;
  Eigen::Vector3d est_hole_, tip_in_tool_;
  Eigen::Isometry3d tool0_ = Eigen::Isometry3d::Identity(), goal_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d start_tip_ = Eigen::Vector3d::Zero(), tip_des_ = Eigen::Vector3d::Zero();
  Phase phase_ = kApproach;
  double t0_ = 0.0, t_prev_ = 0.0, phase_t0_ = 0.0;
};

// A tool pose target from outside the loop (a learned policy, a teleoperation thread, the Python binding):
// setTarget() publishes the latest world-frame pose through a LatestValue, and every cycle the source tracks
// the latest one it fetched with a WorldPoseTracker (so with the scenarios' speed limits). Until a first
// target arrives it holds the tool pose FK(q*) of the desired state it took over from.
class PoseTargetSource final : public ReferenceSource {
 public:
  // ---- Non-real-time ----
  PoseTargetSource(const RobotModel& model, double period);
  // Producer (one thread). An invalid pose (not finite, rotation not orthonormal) is kept by the tracker's
  // front-end as "no new goal" (it keeps the previous one): check before sending.
  void setTarget(const Eigen::Isometry3d& world_T_tool) { target_.publish(world_T_tool); }

  // ---- Real-time safe (loop thread) ----
  void begin(double t, const JointState& measured, const DesiredJointState& current) override;
  void reference(double t, const JointState& measured, DesiredJointState& out) override;
  const Eigen::Isometry3d& goal() const { return goal_; }  // world, the pose being tracked

 private:
  WorldPoseTracker tracker_;
  KinematicsData kin_;
  LatestValue<Eigen::Isometry3d> target_;
  Eigen::Isometry3d goal_ = Eigen::Isometry3d::Identity();
};

}  // namespace compliant
