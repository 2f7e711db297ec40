// Trajectory sampling cost: a 100-point quintic trajectory for 7 joints (the Gen3), sampled at random
// times inside it. Linked into compliant_bench (benchmark main defined elsewhere).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "compliant/trajectory/trajectory_follower.hpp"

namespace {

using namespace compliant;

void BM_SampleQuintic100(benchmark::State& state) {
  constexpr std::size_t kJoints = 7, kPoints = 100;
  FollowerConfig cfg;
  for (std::size_t j = 0; j < kJoints; ++j) cfg.joint_names.push_back("joint_" + std::to_string(j + 1));
  cfg.lower_limits = Eigen::VectorXd::Constant(kJoints, -3.0);
  cfg.upper_limits = Eigen::VectorXd::Constant(kJoints, 3.0);
  cfg.max_velocity = Eigen::VectorXd::Constant(kJoints, 2.0);
  cfg.max_acceleration = Eigen::VectorXd::Constant(kJoints, 10.0);
  cfg.max_points = kPoints;
  TrajectoryFollower follower(cfg);

  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), vel(-1.0, 1.0), acc(-3.0, 3.0);
  JointTrajectory jt;
  jt.joint_names = cfg.joint_names;
  for (std::size_t k = 0; k < kPoints; ++k) {
    JointTrajectoryPoint p;
    p.time_from_start = 0.1 * static_cast<double>(k + 1);
    for (std::size_t j = 0; j < kJoints; ++j) {
      p.positions.push_back(pos(rng));
      p.velocities.push_back(vel(rng));
      p.accelerations.push_back(acc(rng));
    }
    jt.points.push_back(p);
  }
  TrajectoryBuffer buffer = follower.makeBuffer();
  if (!follower.prepare(jt, buffer)) {
    state.SkipWithError("trajectory rejected");
    return;
  }
  follower.reset(Eigen::VectorXd::Zero(kJoints), 0.0);
  follower.setTrajectory(buffer, 0.0);

  // Random times inside the trajectory, drawn up front so the RNG is not measured.
  std::vector<double> times(4096);
  std::uniform_real_distribution<double> when(0.0, 0.1 * kPoints - 1e-3);
  for (double& t : times) t = when(rng);
  DesiredJointState desired = follower.makeDesired();
  std::size_t i = 0;
  for (auto _ : state) {
    follower.sample(times[i++ & 4095], desired);
    benchmark::DoNotOptimize(desired.q.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_SampleQuintic100);

}  // namespace
