// Real-time safety: no heap allocation in sample(), setSetpoint(), setTrajectory() (buffer copy),
// buffer copy-assignment / swap and check() over 10 000 cycles, counted by tests/support's allocation
// counter (operator new, and malloc outside sanitizer builds) inside the measured window only.
#include <gtest/gtest.h>

#include <random>

#include "follower_fixture.hpp"
#include "support/allocation_counter.hpp"

namespace compliant {
namespace {

using CountingWindow = test::ScopedAllocationCount;

TEST(TrajectoryNoAlloc, CounterWorks) {
  long n = 0;
  {
    CountingWindow w;
    auto* v = new std::vector<double>(100);
    delete v;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(50);  // Eigen: malloc
    (void)x;
    n = w.count();
  }
  EXPECT_GE(n, 1);  // operator new always; Eigen's malloc too outside sanitizer builds
}

TEST(TrajectoryNoAlloc, TenThousandCyclesOfSampleSetpointSwapAndCheck) {
  const FollowerConfig cfg = test::makeConfig(7, 100, 6);
  TrajectoryFollower f(cfg);
  std::mt19937 rng(5);
  // Non-RT side, before the window: two prepared trajectories, an empty one, a setpoint, work buffers.
  TrajectoryBuffer a = f.makeBuffer(), b = f.makeBuffer(), empty = f.makeBuffer(), mailbox = f.makeBuffer();
  JointTrajectory ja = test::randomTrajectory(cfg, 100, rng);
  ja.path_tolerance.push_back({"j0", 1e-6, 0.0});  // trips on purpose: exercises abort + reason text
  ASSERT_TRUE(f.prepare(ja, a).ok);
  ASSERT_TRUE(f.prepare(test::randomTrajectory(cfg, 30, rng, SplineKind::kCubic), b).ok);
  ASSERT_TRUE(f.prepare(JointTrajectory{}, empty).ok);
  StreamSetpoint sp = f.makeSetpoint();
  DesiredJointState d = f.makeDesired();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7), dq = Eigen::VectorXd::Zero(7);
  f.reset(q, 0.0);

  long allocations = -1;
  double t = 0.0;
  {
    CountingWindow w;
    for (int i = 0; i < 10000; ++i) {
      t = i * test::kDt;
      if (i % 2000 == 0) {
        mailbox = a;  // copy-assignment between same-shape buffers
        f.setTrajectory(mailbox, t);
      } else if (i % 2000 == 700) {
        mailbox.swap(b);
        f.setTrajectory(mailbox, t + 0.0);
        mailbox.swap(b);
        TrajectoryBuffer& queued = b;
        queued.start_time = t + 0.1;  // a future start: queued, then spliced in by sample()
        f.setTrajectory(queued, t);
        queued.start_time = 0.0;
      } else if (i % 2000 >= 1000 && i % 2000 < 1500) {
        for (Eigen::Index j = 0; j < 7; ++j) sp.positions[j] = 0.5 * std::sin(t + static_cast<double>(j));
        sp.has_velocities = (i % 2 == 0);
        f.setSetpoint(sp, t);
      } else if (i % 2000 == 1900) {
        f.setTrajectory(empty, t);
      } else if (i % 2000 == 1950) {
        sp.positions[0] = std::nan("");
        f.setSetpoint(sp, t);  // rejected, with a reason printed into a fixed buffer
      }
      f.sample(t, d);
      q = d.q;
      q[1] += 0.001;
      dq = d.dq;
      f.check(q, dq, t);
      (void)f.result().reason;
    }
    allocations = w.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(d.q.allFinite());
}

}  // namespace
}  // namespace compliant
