// DynamicsData against KDL's ChainDynParam (M, C·q̇, g), against itself (finite differences of M give C·q̇
// and Cᵀq̇; the energy and momentum balances hold along an integrated motion), against KinematicsData's
// gravity and an analytic planar arm; and compute() allocates nothing.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <kdl/chaindynparam.hpp>
#include <random>

#include "compliant/model/dynamics.hpp"
#include "compliant/model/kinematics.hpp"
#include "support/allocation_counter.hpp"
#include "support/planar_arm.hpp"

namespace compliant {
namespace {

struct ModelCase {
  std::string name;
  std::string urdf_file;  // repository-relative, or empty: urdf_xml
  std::string urdf_xml;
  std::string base, tip;
  RobotModel load() const {
    return urdf_file.empty() ? RobotModel::fromUrdfString(urdf_xml, base, tip)
                             : RobotModel::fromUrdfFile(test::repoPath(urdf_file), base, tip);
  }
};

std::vector<ModelCase> modelCases() {
  return {{"Gen3", "models/gen3_2f85.urdf", "", "base_link", "tool_frame"},
          {"FrankRight", "models/frank.urdf", "", "right_base_link", "right_tool_frame"},
          {"FrankLeft", "models/frank.urdf", "", "left_base_link", "left_tool_frame"},
          {"ContinuousPrismatic", "", test::continuousAndPrismaticUrdf(), "base", "slider"}};
}

// q inside the limits (±π for continuous joints), q̇ within ±min(velocity limit, 2).
struct State {
  Eigen::VectorXd q, dq;
};
State randomState(const RobotModel& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s{Eigen::VectorXd(m.dof()), Eigen::VectorXd(m.dof())};
  for (std::size_t i = 0; i < m.dof(); ++i) {
    const double lo = std::isfinite(m.lowerLimits()[i]) ? m.lowerLimits()[i] : -M_PI;
    const double hi = std::isfinite(m.upperLimits()[i]) ? m.upperLimits()[i] : M_PI;
    s.q[i] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * u(rng);
    s.dq[i] = std::min(m.velocityLimits()[i], 2.0) * u(rng);
  }
  return s;
}

class Dynamics : public ::testing::TestWithParam<ModelCase> {
 protected:
  RobotModel model = GetParam().load();
  std::mt19937 rng{42};
};

TEST_P(Dynamics, AgreesWithKdlChainDynParam) {
  DynamicsData dyn(model);
  const Eigen::Vector3d& g = model.gravity();
  KDL::ChainDynParam kdl(model.chain(), KDL::Vector(g.x(), g.y(), g.z()));
  const unsigned n = static_cast<unsigned>(model.dof());
  KDL::JntArray q(n), dq(n), coriolis(n), gravity(n);
  KDL::JntSpaceInertiaMatrix M(n);
  for (int trial = 0; trial < 200; ++trial) {
    const State s = randomState(model, rng);
    q.data = s.q;
    dq.data = s.dq;
    ASSERT_EQ(kdl.JntToMass(q, M), 0);
    ASSERT_EQ(kdl.JntToCoriolis(q, dq, coriolis), 0);
    ASSERT_EQ(kdl.JntToGravity(q, gravity), 0);
    dyn.compute(s.q, s.dq);
    EXPECT_LT((dyn.massMatrix() - M.data).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial << "\n"
                                                                       << dyn.massMatrix() << "\n\n"
                                                                       << M.data;
    EXPECT_LT((dyn.coriolisTorque() - coriolis.data).cwiseAbs().maxCoeff(), 1e-9)
        << "trial " << trial << "\n"
        << dyn.coriolisTorque().transpose() << "\n"
        << coriolis.data.transpose();
    EXPECT_LT((dyn.gravityTorque() - gravity.data).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
  }
}

TEST_P(Dynamics, MassMatrixIsSymmetricPositiveDefiniteAndGivesTheMomentum) {
  DynamicsData dyn(model);
  for (int trial = 0; trial < 100; ++trial) {
    const State s = randomState(model, rng);
    dyn.compute(s.q, s.dq);
    const Eigen::MatrixXd& M = dyn.massMatrix();
    EXPECT_EQ((M - M.transpose()).cwiseAbs().maxCoeff(), 0.0);
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues();
    EXPECT_GT(eig.minCoeff(), 1e-6 * eig.maxCoeff()) << "trial " << trial << ": eigenvalues " << eig.transpose();
    EXPECT_LT((dyn.momentum() - M * s.dq).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
  }
}

TEST_P(Dynamics, GravityEqualsKinematicsData) {
  DynamicsData dyn(model);
  KinematicsData kin(model);
  for (int trial = 0; trial < 100; ++trial) {
    const State s = randomState(model, rng);
    dyn.compute(s.q, DynamicsData::kGravity);
    kin.compute(s.q, KinematicsData::kGravity);
    EXPECT_LT((dyn.gravityTorque() - kin.gravityTorque()).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
  }
}

// Lagrange with T = ½q̇ᵀMq̇: C·q̇ = Ṁq̇ − ½∂(q̇ᵀMq̇)/∂q and Cᵀq̇ = ½∂(q̇ᵀMq̇)/∂q (Christoffel C), from central
// differences of M along q̇ (Ṁq̇) and along each joint. Step h = 1e-5: truncation ~h² ≈ 1e-10, rounding
// ~1e-16/h ≈ 1e-11 (|M| ~ 1 kg·m², |q̇| ≤ 2 rad/s).
TEST_P(Dynamics, CoriolisTermsMatchFiniteDifferencesOfTheMassMatrix) {
  DynamicsData dyn(model), probe(model);
  const double h = 1e-5;
  const Eigen::Index n = static_cast<Eigen::Index>(model.dof());
  for (int trial = 0; trial < 50; ++trial) {
    const State s = randomState(model, rng);
    dyn.compute(s.q, s.dq);
    probe.compute(s.q + h * s.dq);
    Eigen::MatrixXd M_dot = probe.massMatrix();
    probe.compute(s.q - h * s.dq);
    M_dot = (M_dot - probe.massMatrix()) / (2 * h);
    Eigen::VectorXd half_grad(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      Eigen::VectorXd q = s.q;
      q[k] += h;
      probe.compute(q);
      const double plus = s.dq.dot(probe.massMatrix() * s.dq);
      q[k] -= 2 * h;
      probe.compute(q);
      half_grad[k] = 0.5 * (plus - s.dq.dot(probe.massMatrix() * s.dq)) / (2 * h);
    }
    EXPECT_LT((dyn.coriolisTorque() - (M_dot * s.dq - half_grad)).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
    EXPECT_LT((dyn.coriolisTransposeTorque() - half_grad).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
  }
}

// Free motion under τ = g(q) + u(t), integrated with RK4 (dt = 0.1 ms, 0.4 s) together with the work
// ∫q̇ᵀu dt and the observer's integral ∫(u + Cᵀq̇) dt: kinetic energy changes by the work,
// d/dt(½q̇ᵀMq̇) = q̇ᵀ(τ − g), and the momentum by the integral, ṗ = τ − g + Cᵀq̇ (De Luca's β = g − Cᵀq̇).
// An error in C·q̇ along q̇ breaks the first, an error in Cᵀq̇ the second.
TEST_P(Dynamics, EnergyAndMomentumBalanceAlongAnIntegratedMotion) {
  DynamicsData dyn(model);
  const Eigen::Index n = static_cast<Eigen::Index>(model.dof());
  const State s0 = randomState(model, rng);
  const Eigen::VectorXd amplitude = Eigen::VectorXd::LinSpaced(n, 2.0, 0.5);
  auto u = [&](double t) { return Eigen::VectorXd(amplitude * std::sin(7.0 * t)); };
  // State x = (q, q̇, work, ∫(u + Cᵀq̇)dt); ẋ = (q̇, M⁻¹(u − C·q̇), q̇ᵀu, u + Cᵀq̇).
  const Eigen::Index dim = 3 * n + 1;
  auto derivative = [&](double t, const Eigen::VectorXd& x) {
    const Eigen::VectorXd q = x.head(n), dq = x.segment(n, n);
    dyn.compute(q, dq, DynamicsData::kAll);
    Eigen::VectorXd dx(dim);
    dx.head(n) = dq;
    dx.segment(n, n) = dyn.massMatrix().llt().solve(u(t) - dyn.coriolisTorque());
    dx[2 * n] = dq.dot(u(t));
    dx.tail(n) = u(t) + dyn.coriolisTransposeTorque();
    return dx;
  };
  auto energyAndMomentum = [&](const Eigen::VectorXd& x) {
    dyn.compute(x.head(n), x.segment(n, n), DynamicsData::kAll);
    return std::make_pair(0.5 * x.segment(n, n).dot(dyn.massMatrix() * x.segment(n, n)),
                          Eigen::VectorXd(dyn.momentum()));
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(dim);
  x.head(n) = s0.q;
  x.segment(n, n) = s0.dq;
  const auto [T0, p0] = energyAndMomentum(x);
  const double dt = 1e-4;
  double t = 0.0;
  for (int k = 0; k < 4000; ++k, t += dt) {
    const Eigen::VectorXd k1 = derivative(t, x);
    const Eigen::VectorXd k2 = derivative(t + dt / 2, x + dt / 2 * k1);
    const Eigen::VectorXd k3 = derivative(t + dt / 2, x + dt / 2 * k2);
    const Eigen::VectorXd k4 = derivative(t + dt, x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const auto [T1, p1] = energyAndMomentum(x);
  ASSERT_GT((x.head(n) - s0.q).norm(), 0.1) << "the arm should have moved";
  EXPECT_NEAR(T1 - T0, x[2 * n], 1e-8 * std::max(1.0, T0)) << "T0 " << T0 << " T1 " << T1;
  EXPECT_LT((p1 - p0 - x.tail(n)).cwiseAbs().maxCoeff(), 1e-8) << (p1 - p0).transpose() << "\n"
                                                               << x.tail(n).transpose();
}

TEST_P(Dynamics, ComputeDoesNotAllocate) {
  DynamicsData dyn(model);
  std::vector<State> states;
  for (int k = 0; k < 20; ++k) states.push_back(randomState(model, rng));
  std::size_t allocations = 0;
  {
    test::ScopedAllocationCount count;
    for (int k = 0; k < 1000; ++k) {
      const State& s = states[static_cast<std::size_t>(k % 20)];
      dyn.compute(s.q, s.dq, DynamicsData::kAll);
      dyn.compute(s.q, s.dq, DynamicsData::kCoriolis | DynamicsData::kGravity);
      dyn.compute(s.q);
    }
    allocations = count.count();
  }
  EXPECT_EQ(allocations, 0u);
  // The counter itself works: a fresh container allocates (operator new is counted in every build; Eigen's
  // malloc outside sanitizer builds).
  test::ScopedAllocationCount count;
  std::vector<double> probe(100);
  EXPECT_GT(count.count(), 0u);
  EXPECT_EQ(probe.size(), 100u);
  if (test::allocationCountingCoversMalloc()) {
    const std::size_t before = count.count();
    Eigen::VectorXd eigen_probe(100);
    EXPECT_GT(count.count(), before);
    EXPECT_EQ(eigen_probe.size(), 100);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, Dynamics, ::testing::ValuesIn(modelCases()),
                         [](const ::testing::TestParamInfo<ModelCase>& param_info) { return param_info.param.name; });

// The planar two-link arm of point masses m1, m2 at the link ends (iyy = 1e-6 each), gravity along −z:
// M = [m1 l1² + m2(l1² + l2² + 2 l1 l2 c2) + 2ε,  m2(l2² + l1 l2 c2) + ε;  ·,  m2 l2² + ε],
// C·q̇ = m2 l1 l2 s2 (−(2 q̇1 q̇2 + q̇2²), q̇1²).
TEST(DynamicsAnalytic, PlanarTwoLinkArm) {
  const double l1 = 0.7, l2 = 0.4, m1 = 2.0, m2 = 1.5, eps = 1e-6;
  const RobotModel model = RobotModel::fromUrdfString(test::planarTwoLinkUrdf(l1, l2, m1, m2), "base", "tip");
  DynamicsData dyn(model);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector2d q(u(rng), u(rng)), dq(u(rng), u(rng));
    dyn.compute(q, dq);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    Eigen::Matrix2d M;
    M(0, 0) = m1 * l1 * l1 + m2 * (l1 * l1 + l2 * l2 + 2 * l1 * l2 * c2) + 2 * eps;
    M(0, 1) = M(1, 0) = m2 * (l2 * l2 + l1 * l2 * c2) + eps;
    M(1, 1) = m2 * l2 * l2 + eps;
    const double k = m2 * l1 * l2 * s2;
    const Eigen::Vector2d Cdq(-k * (2 * dq[0] * dq[1] + dq[1] * dq[1]), k * dq[0] * dq[0]);
    EXPECT_LT((dyn.massMatrix() - M).cwiseAbs().maxCoeff(), 1e-9) << dyn.massMatrix() << "\n\n" << M;
    EXPECT_LT((dyn.coriolisTorque() - Cdq).cwiseAbs().maxCoeff(), 1e-9);
  }
}

}  // namespace
}  // namespace compliant
