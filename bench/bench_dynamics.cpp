// DynamicsData (M, C·q̇, g and the observer terms p, Cᵀq̇ in one fused pass) beside KDL's ChainDynParam
// (the baseline), on Frank's right arm (models/frank.urdf, gravity along the base y axis).
#include <benchmark/benchmark.h>

#include <kdl/chaindynparam.hpp>

#include "compliant/model/dynamics.hpp"
#include "support/allocation_counter.hpp"

namespace compliant {
namespace {

const std::string kRoot = COMPLIANT_SOURCE_DIR;
const Eigen::VectorXd kHome =
    (Eigen::VectorXd(7) << 0, 0.26179939, 3.14159265, -2.26892803, 0, 0.95993109, 1.57079633).finished();

RobotModel rightArm() {
  return RobotModel::fromUrdfFile(kRoot + "/models/frank.urdf", "right_base_link", "right_tool_frame");
}

// A state that moves a little every call.
void wiggle(std::int64_t k, Eigen::VectorXd& q, Eigen::VectorXd& dq) {
  const double s = std::sin(0.001 * static_cast<double>(k));
  q = kHome.array() + 0.01 * s;
  dq.setConstant(0.3 + 0.05 * s);
}

void reportAllocations(benchmark::State& state, std::size_t allocations) {
  state.counters["allocs_per_call"] =
      benchmark::Counter(static_cast<double>(allocations) / static_cast<double>(state.iterations()));
}

void BM_DynamicsFused(benchmark::State& bench, unsigned outputs) {
  const RobotModel model = rightArm();
  DynamicsData dyn(model);
  Eigen::VectorXd q = kHome, dq = Eigen::VectorXd::Zero(7);
  std::int64_t k = 0;
  test::ScopedAllocationCount count;
  for (auto _ : bench) {
    wiggle(++k, q, dq);
    dyn.compute(q, dq, outputs);
    benchmark::DoNotOptimize(dyn.massMatrix().data());
    benchmark::DoNotOptimize(dyn.coriolisTorque().data());
    benchmark::DoNotOptimize(dyn.gravityTorque().data());
  }
  reportAllocations(bench, count.count());
}
void BM_Dynamics_M(benchmark::State& bench) { BM_DynamicsFused(bench, DynamicsData::kMass); }
void BM_Dynamics_CoriolisGravity(benchmark::State& bench) {
  BM_DynamicsFused(bench, DynamicsData::kCoriolis | DynamicsData::kGravity);
}
void BM_Dynamics_All(benchmark::State& bench) {
  BM_DynamicsFused(bench, DynamicsData::kMass | DynamicsData::kCoriolis | DynamicsData::kGravity);
}
// M, C·q̇, g and the observer's p = M·q̇ and Cᵀq̇.
void BM_Dynamics_AllWithObserverTerms(benchmark::State& bench) { BM_DynamicsFused(bench, DynamicsData::kAll); }
BENCHMARK(BM_Dynamics_M);
BENCHMARK(BM_Dynamics_CoriolisGravity);
BENCHMARK(BM_Dynamics_All);
BENCHMARK(BM_Dynamics_AllWithObserverTerms);

enum KdlParts : unsigned { kKdlMass = 1u, kKdlCoriolis = 2u, kKdlGravity = 4u };

void BM_DynamicsKdl(benchmark::State& bench, unsigned parts) {
  const RobotModel model = rightArm();
  const Eigen::Vector3d& g = model.gravity();
  KDL::ChainDynParam dyn(model.chain(), KDL::Vector(g.x(), g.y(), g.z()));
  KDL::JntArray q(7), dq(7), coriolis(7), gravity(7);
  KDL::JntSpaceInertiaMatrix M(7);
  Eigen::VectorXd q_e = kHome, dq_e = Eigen::VectorXd::Zero(7);
  std::int64_t k = 0;
  test::ScopedAllocationCount count;
  for (auto _ : bench) {
    wiggle(++k, q_e, dq_e);
    q.data = q_e;
    dq.data = dq_e;
    if (parts & kKdlMass) dyn.JntToMass(q, M);
    if (parts & kKdlCoriolis) dyn.JntToCoriolis(q, dq, coriolis);
    if (parts & kKdlGravity) dyn.JntToGravity(q, gravity);
    benchmark::DoNotOptimize(M.data.data());
    benchmark::DoNotOptimize(coriolis.data.data());
    benchmark::DoNotOptimize(gravity.data.data());
  }
  reportAllocations(bench, count.count());
}
void BM_Dynamics_Kdl_M(benchmark::State& bench) { BM_DynamicsKdl(bench, kKdlMass); }
void BM_Dynamics_Kdl_CoriolisGravity(benchmark::State& bench) { BM_DynamicsKdl(bench, kKdlCoriolis | kKdlGravity); }
void BM_Dynamics_Kdl_All(benchmark::State& bench) { BM_DynamicsKdl(bench, kKdlMass | kKdlCoriolis | kKdlGravity); }
BENCHMARK(BM_Dynamics_Kdl_M);
BENCHMARK(BM_Dynamics_Kdl_CoriolisGravity);
BENCHMARK(BM_Dynamics_Kdl_All);

}  // namespace
}  // namespace compliant
