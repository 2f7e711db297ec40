// The shipped configs estimate the motor angle across a Gen3's joint springs (motor_angle_from_torque, with
// the K_s⁻¹·g offset that belongs to it). The tests' rigid plants and mock hardware have no spring, so their
// controllers run without it, as on the simulator's ideal plant (sim/: matchJointModel).
#pragma once

#include "compliant/setup/controller_setup.hpp"

namespace compliant::test {

inline ControllerSetup forRigidJoints(ControllerSetup setup) {
  for (ArmSetup& a : setup.arms) a.options.motor_angle_from_torque = a.options.flexible_joint_offset = false;
  return setup;
}

}  // namespace compliant::test
