// The outside project of tests/package_consumer: loads a configuration from the installed package and runs
// one cycle of the law (README: "From another CMake project").
#include <compliant/control/compliant_controller.hpp>
#include <compliant/core/version.hpp>
#include <compliant/setup/controller_setup.hpp>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const compliant::ControllerSetup setup = compliant::loadControllerSetup(argv[1]);
  const compliant::ArmSetup& arm = setup.arms.front();
  compliant::CompliantController controller(arm.model, arm.options, arm.profile(arm.initial_profile));
  compliant::JointState state(static_cast<Eigen::Index>(arm.model.dof()));
  compliant::JointTarget target(state.q.size());
  const compliant::ControlOutput& out = controller.update(state, target, 0.001);
  std::printf("consumer (compliant_control %s): %zu joints, status %s\n", compliant::kVersion, arm.model.dof(),
              compliant::toString(out.status));
  return out.tau.allFinite() ? 0 : 1;
}
