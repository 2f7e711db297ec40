// The signals one control cycle exchanges with an arm. All vectors have one entry per chain joint, in the
// model's joint order. Units: rad, rad/s, rad/s², N·m (m, m/s, N for prismatic joints).
#pragma once

#include <Eigen/Core>

namespace compliant {

// What the robot reports.
struct JointState {
  Eigen::VectorXd q;      // link-side joint position (n) [rad]
  Eigen::VectorXd dq;     // link-side joint velocity (n) [rad/s]
  Eigen::VectorXd tau_J;  // joint torque sensor reading (n) [N·m], in the robot's own sign convention
                          // (ControllerOptions::torque_sensor_sign maps it to the link-side torque)
  JointState() = default;
  explicit JointState(Eigen::Index n) : q(Eigen::VectorXd::Zero(n)), dq(q), tau_J(q) {}
};

// What the trajectory layer asks for.
struct JointTarget {
  Eigen::VectorXd q;    // desired position (n) [rad]
  Eigen::VectorXd dq;   // desired velocity (n) [rad/s]
  Eigen::VectorXd ddq;  // desired acceleration (n) [rad/s²]; carried for logging and front-ends
  JointTarget() = default;
  explicit JointTarget(Eigen::Index n) : q(Eigen::VectorXd::Zero(n)), dq(q), ddq(q) {}
};

}  // namespace compliant
