// One differential-IK step of the Cartesian front-end for the Gen3 (FK + Jacobian + damped solve +
// null-space posture).
#include <benchmark/benchmark.h>

#include "compliant/trajectory/cartesian_frontend.hpp"

namespace compliant {
namespace {

void BM_IkStepGen3(benchmark::State& bench) {
  const RobotModel model =
      RobotModel::fromUrdfFile(std::string(COMPLIANT_SOURCE_DIR) + "/models/gen3_2f85.urdf", "base_link", "tool_frame");
  CartesianFrontEnd ik(model, {});
  const Eigen::VectorXd home =
      (Eigen::VectorXd(7) << 0, 0.26179939, 3.14159265, -2.26892803, 0, 0.95993109, 1.57079633).finished();
  ik.reset(home);
  Eigen::Isometry3d goal = ik.target();
  goal.translation().x() += 0.1;
  ik.setTarget(goal);
  JointTarget out(7);
  for (auto _ : bench) {
    ik.step(0.001, out);
    benchmark::DoNotOptimize(out.q.data());
  }
}
BENCHMARK(BM_IkStepGen3);

}  // namespace
}  // namespace compliant
