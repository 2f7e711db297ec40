// 01 — the compliant law on its own: load the Gen3 configuration, start on the measured state, and run
// cycles. Replace the fake "robot" lines with your driver's read/write.
//
//     build/examples/example_01_one_arm [CONFIG]   (config/gen3.yaml of the source tree by default)
#include <cstdio>

#include <compliant/control/compliant_controller.hpp>
#include <compliant/setup/controller_setup.hpp>

int main(int argc, char** argv) {
  const std::string config = argc > 1 ? argv[1] : COMPLIANT_SOURCE_DIR "/config/gen3.yaml";
  const compliant::ControllerSetup setup = compliant::loadControllerSetup(config);
  const compliant::ArmSetup& arm = setup.arm("arm");
  compliant::CompliantController controller(arm.model, arm.options, arm.profile("combined"));
  controller.setBlendProfiles(arm.profile("joint"), arm.profile("task"));

  compliant::JointState state(7);                  // q [rad], dq [rad/s], tau_J [N·m] as the robot reports them
  compliant::JointTarget target(7);                // q*, dq*, ddq* from a trajectory or a stream
  state.q << 0, 0.26, 3.14, -2.27, 0, 0.96, 1.57;  // robot.read(state)
  // A robot at rest: its torque sensors read the gravity load (with Kinova's sign, the negative of it).
  compliant::KinematicsData kinematics(arm.model);
  kinematics.compute(state.q);
  state.tau_J = arm.options.torque_sensor_sign * kinematics.gravityTorque();
  target.q = state.q;  // hold where the arm is
  controller.start(state);

  for (int k = 0; k < 2000; ++k) {
    if (k == 1000) controller.setBlend(1.0, 0.5);  // towards task-only compliance over 0.5 s
    const compliant::ControlOutput& out = controller.update(state, target, 0.001);
    if (compliant::isFault(out.status)) std::printf("fault: %s\n", compliant::toString(out.status));
    // robot.write(out.tau); robot.read(state);
  }
  const compliant::ControlOutput& out = controller.lastOutput();
  std::printf("tau = [");
  for (Eigen::Index i = 0; i < out.tau.size(); ++i) std::printf(" %.3f", out.tau[i]);
  std::printf(" ] N·m (gravity compensation while holding)\n");
  return 0;
}
