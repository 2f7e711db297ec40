// CartesianFrontEnd: turns streamed tool poses into joint setpoints, for teleoperation and Cartesian
// waypoints. Each step is one damped-least-squares differential-IK update of its own joint setpoint q_s:
//     v  = K·e(x*, FK(q_s))                              (6-D twist towards the target, speed-limited)
//     q̇ = J#·v + (I − J#J)·k_p·(q_posture − q_s),   J# = Jᵀ(JJᵀ + λ²I)⁻¹
// with λ growing as the manipulability √det(JJᵀ) falls below a threshold, so joint velocities stay bounded
// at and near singular configurations; q̇ is scaled to the joint velocity limits and q_s is kept inside the
// joint limits. The output is a JointTarget (q*, q̇*) for the controller. Real-time safe after construction.
#pragma once

#include "compliant/core/error.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "compliant/core/joint_state.hpp"
#include "compliant/model/kinematics.hpp"
#include "compliant/model/robot_model.hpp"

namespace compliant {

struct CartesianFrontEndOptions {
  double pose_gain = 10.0;                  // K [1/s]: error → twist
  double max_linear_speed = 0.25;           // [m/s]
  double max_angular_speed = 1.0;           // [rad/s]
  double damping = 0.05;                    // λ_max of the damped pseudo-inverse
  double manipulability_threshold = 0.005;  // below this √det(JJᵀ), λ ramps up to λ_max
  Eigen::VectorXd posture;                  // null-space posture (n) [rad]; empty: the configuration at reset()
  double posture_gain = 1.0;                // k_p [1/s]
  Eigen::VectorXd max_velocity;             // |q̇| bound (n) [rad/s]; empty: the URDF velocity limits
  double limit_margin = 0.02;               // keep q_s this far inside position limits [rad]
};

class CartesianFrontEnd {
 public:
  // Throws InvalidArgument naming a wrong option. The model must outlive the front-end.
  CartesianFrontEnd(const RobotModel& model, CartesianFrontEndOptions options);

  // Real-time safe from here on.
  // Starts from joint configuration q (typically the measured one); the target becomes FK(q).
  void reset(const Eigen::VectorXd& q);
  // A new tool pose in the base frame. Returns false (and keeps the old target) if it is not finite or
  // its rotation is not orthonormal.
  bool setTarget(const Eigen::Isometry3d& target);
  // Advances q_s by dt [s]; writes q*, q̇* (q̈* = 0).
  void step(double dt, JointTarget& out);

  const Eigen::Isometry3d& target() const { return target_; }
  const Eigen::Isometry3d& setpointPose() const { return kin_.tipPose(); }  // FK(q_s) of the last step
  double manipulability() const { return manipulability_; }

 private:
  const RobotModel* model_;
  CartesianFrontEndOptions options_;
  KinematicsData kin_;
  Eigen::Isometry3d target_ = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q_, dq_, null_motion_, lower_, upper_;
  double manipulability_ = 0.0;
  bool posture_from_reset_ = false;
};

}  // namespace compliant
