// One full ControlLoop cycle for both of Frank's arms against MockHardware (no physics beyond the mock's
// decoupled integrators): read → hand-overs → follower sample/check → CompliantController::update ×2 →
// write → fault log + telemetry push → feedback. The telemetry ring is drained outside the timed region.
// Also a baseline: the two controller updates alone, so the runtime's own overhead reads as the difference.
#include <benchmark/benchmark.h>

#include "support/allocation_counter.hpp"
#include "support/frank_rig.hpp"

namespace compliant {
namespace {

void drainTelemetry(ControlLoop& loop) {
  while (loop.telemetry().front() != nullptr) loop.telemetry().pop();
}

void BM_LoopCycleFrankNoPhysics(benchmark::State& bench) {
  LoopOptions options;
  options.telemetry_capacity = 1024;
  test::FrankRig rig(ClockKind::kSimulated, options);
  // A trajectory on the left arm and a setpoint stream on the right, so the follower does real work.
  JointTrajectory traj;
  traj.joint_names = rig.arms[0]->jointNames();
  const Eigen::VectorXd q0 = test::frankPosture();
  for (int k = 1; k <= 10; ++k) {
    JointTrajectoryPoint p;
    p.time_from_start = 0.5 * k;
    for (Eigen::Index j = 0; j < 7; ++j)
      p.positions.push_back(q0[j] + 0.05 * std::sin(0.3 * k + static_cast<double>(j)));
    p.velocities.assign(7, 0.0);
    p.accelerations.assign(7, 0.0);
    traj.points.push_back(p);
  }
  rig.loop->cycle();
  rig.arms[0]->sendTrajectory(traj);
  StreamSetpoint sp = rig.arms[1]->follower().makeSetpoint();
  sp.positions = q0;
  std::size_t allocations = 0;
  std::int64_t k = 0;
  for (auto _ : bench) {
    if (++k % 100 == 0) {  // a new setpoint every 100 cycles, sent outside the timed region
      bench.PauseTiming();
      sp.positions[0] = q0[0] + 0.01 * std::sin(0.01 * static_cast<double>(k));
      rig.arms[1]->sendSetpoint(sp);
      drainTelemetry(*rig.loop);
      bench.ResumeTiming();
    }
    test::ScopedAllocationCount count;
    benchmark::DoNotOptimize(rig.loop->cycle());
    allocations += count.count();
  }
  bench.counters["allocs_per_cycle"] =
      benchmark::Counter(static_cast<double>(allocations) / static_cast<double>(bench.iterations()));
  bench.counters["telemetry_dropped"] = static_cast<double>(rig.loop->telemetryDropped());
}
BENCHMARK(BM_LoopCycleFrankNoPhysics);

// Baseline: the two controller updates of a cycle alone, on the same rig's controllers.
void BM_ControllerUpdatesOnlyFrank(benchmark::State& bench) {
  test::FrankRig rig;
  std::vector<JointState> states(2, JointState(7));
  JointTarget target(7);
  target.q = test::frankPosture();
  for (auto& s : states) s.q = target.q;
  for (std::size_t i = 0; i < 2; ++i) rig.controllers[i]->start(states[i]);
  std::int64_t k = 0;
  for (auto _ : bench) {
    const double s = std::sin(0.001 * static_cast<double>(++k));
    for (std::size_t i = 0; i < 2; ++i) {
      states[i].q = target.q.array() + 0.01 * s;
      benchmark::DoNotOptimize(rig.controllers[i]->update(states[i], target, 0.001).tau.data());
    }
  }
}
BENCHMARK(BM_ControllerUpdatesOnlyFrank);

}  // namespace
}  // namespace compliant
