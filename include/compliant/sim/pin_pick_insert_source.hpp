// PinPickInsertSource: the paper's experiment as the paper ran it (Mitchell et al. 2025 on RAMP): the right arm
// picks the pin standing in its fixture, carries it to the hole and inserts it, the poses of both known only
// from tags (estimates with an error). As the robot runs it, it senses q and the joint torques and commands the
// gripper's driver; the plant's truth never enters.
//
//   open → approach (pre-grasp above the pin) → descend to the grasp → close (wait for the grip) → lift out of
//   the fixture → carry above the hole → down to the hover point → settle (tare F̂) → HoleSearch (descend /
//   search / insert / hold, hole_search.hpp) → release → retract
//
// The moves are a planner's: straight tool paths, minimum-jerk in time, each lasting 1.875·distance / v_peak
// (the peak speed of a minimum-jerk segment is 1.875·d/T), with the tool's orientation held at its start.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "compliant/model/kinematics.hpp"
#include "compliant/runtime/arm_runtime.hpp"
#include "compliant/sim/hole_search.hpp"
#include "compliant/sim/scenario.hpp"
#include "compliant/sim/scenario_targets.hpp"

namespace compliant {

class PinPickInsertSource final : public ReferenceSource {
 public:
  enum Phase : int {
    kOpen = 0,
    kApproach,
    kToGrasp,
    kClose,
    kLift,
    kCarry,
    kToHover,
    kSettle,
    kDescend,  // kDescend … kFailed: HoleSearch's steps
    kSearch,
    kInsert,
    kHoldIn,
    kFailed,
    kRelease,
    kRetract,
    kDone
  };

  // ---- Non-real-time ----
  // `estimated_pin` (world): the pin's frame (its head's top face) as the tags give it; `estimated_hole_top`
  // (world): the hole's. `tip_in_pin` [m]: the pin's tip along the pin's z from its frame (the pin's drawing).
  // `torque_sensor_sign` maps τ_J to the link-side torque (the controller's option).
  PinPickInsertSource(const RobotModel& model, double period, const PinInsertionSpec& insertion,
                      const PinPickSpec& pick, double torque_sensor_sign, const Eigen::Vector3d& estimated_pin,
                      const Eigen::Vector3d& estimated_hole_top, double tip_in_pin);

  // ---- Real-time safe ----
  void begin(double t, const JointState& measured, const DesiredJointState& current) override;
  void reference(double t, const JointState& measured, DesiredJointState& out) override;

  // Inspection (loop thread: the cycle hook).
  Phase phase() const { return phase_; }
  double gripperCommand() const { return gripper_; }  // opening for the gripper's driver [m]
  // The routine's intentional contact: from the descent to the grasp until the pin is out of the fixture, and
  // from the descent to the hole on.
  bool contactExpected() const;
  double liftOffTime() const { return t_lift_; }  // loop time the lift began [s]; < 0 before
  double forceEstimateZ() const { return force_.z(); }
  bool searched() const { return search_.searched(); }
  bool failed() const { return failed_; }                           // the spiral ended without the pin dropping in
  double contactHeight() const { return search_.contactHeight(); }  // tip z at contact, world [m]
  const Eigen::Vector3d& believedTip() const { return tip_; }       // FK(q) through the planned grasp, world [m]

 private:
  // A straight move of the tip's reference from where it is now to `to` (world [m]) at peak speed v [m/s].
  void moveTo(Phase next, const Eigen::Vector3d& to, double v, double t);
  void enter(Phase p, double t);

  WorldPoseTracker tracker_;
  KinematicsData kin_;
  PinInsertionSpec insertion_;
  PinPickSpec pick_;
  ContactForceEstimate force_;
  HoleSearch search_;
  Eigen::Vector3d est_pin_, est_hole_, tip_in_tool_,
      tip_ = Eigen::Vector3d::Zero();  // tip_in_tool_: the pin's tip in the planned grasp
  Eigen::Isometry3d tool0_ = Eigen::Isometry3d::Identity(), goal_ = Eigen::Isometry3d::Identity();
  // The reference of the point tip_in_tool_ (world [m]: the pin's tip once grasped) and the current segment.
  Eigen::Vector3d tip_des_ = Eigen::Vector3d::Zero(), from_ = Eigen::Vector3d::Zero(), to_ = Eigen::Vector3d::Zero();
  Phase phase_ = kOpen;
  double t0_ = 0.0, t_prev_ = 0.0, phase_t0_ = 0.0, segment_T_ = 1.0, t_lift_ = -1.0;
  double gripper_ = 0.0;  // [m]
  bool failed_ = false;
};

}  // namespace compliant
