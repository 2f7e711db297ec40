// Shared helpers for the trajectory tests: a small follower configuration and trajectory builders.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "compliant/trajectory/trajectory_follower.hpp"

namespace compliant::test {

constexpr double kDt = 0.001;  // [s] loop period

inline FollowerConfig makeConfig(std::size_t n = 3, std::size_t max_points = 20, int continuous_joint = -1) {
  FollowerConfig c;
  for (std::size_t j = 0; j < n; ++j) c.joint_names.push_back("j" + std::to_string(j));
  const auto N = static_cast<Eigen::Index>(n);
  c.lower_limits = Eigen::VectorXd::Constant(N, -3.0);
  c.upper_limits = Eigen::VectorXd::Constant(N, 3.0);
  c.max_velocity = Eigen::VectorXd::Constant(N, 2.0);
  c.max_acceleration = Eigen::VectorXd::Constant(N, 10.0);
  c.continuous.assign(n, false);
  if (continuous_joint >= 0) c.continuous[static_cast<std::size_t>(continuous_joint)] = true;
  c.max_points = max_points;
  c.stream_timeout = 0.05;
  return c;
}

// A trajectory for the named joints (all of the follower's if `names` is empty); point k at time
// times[k] with position pos[k][i]; velocities/accelerations filled when requested (set to `vel`).
inline JointTrajectory makeTrajectory(const FollowerConfig& c, const std::vector<double>& times,
                                      const std::vector<std::vector<double>>& pos, bool with_vel = false,
                                      bool with_acc = false, double start_time = 0.0,
                                      std::vector<std::string> names = {}) {
  JointTrajectory t;
  t.joint_names = names.empty() ? c.joint_names : names;
  t.start_time = start_time;
  for (std::size_t k = 0; k < times.size(); ++k) {
    JointTrajectoryPoint p;
    p.time_from_start = times[k];
    p.positions = pos[k];
    if (with_vel) p.velocities.assign(pos[k].size(), 0.0);
    if (with_acc) p.accelerations.assign(pos[k].size(), 0.0);
    t.points.push_back(p);
  }
  return t;
}

// Random quintic trajectory (positions, velocities, accelerations) for all joints of c.
inline JointTrajectory randomTrajectory(const FollowerConfig& c, std::size_t points, std::mt19937& rng,
                                        SplineKind kind = SplineKind::kQuintic, double start_time = 0.0) {
  std::uniform_real_distribution<double> pos(-2.0, 2.0), vel(-1.0, 1.0), acc(-3.0, 3.0), dt(0.2, 0.6);
  JointTrajectory t;
  t.joint_names = c.joint_names;
  t.start_time = start_time;
  double time = 0.0;
  for (std::size_t k = 0; k < points; ++k) {
    time += dt(rng);
    JointTrajectoryPoint p;
    p.time_from_start = time;
    for (std::size_t j = 0; j < c.joint_names.size(); ++j) {
      p.positions.push_back(pos(rng));
      if (kind != SplineKind::kLinear) p.velocities.push_back(vel(rng));
      if (kind == SplineKind::kQuintic) p.accelerations.push_back(acc(rng));
    }
    t.points.push_back(p);
  }
  return t;
}

// Maximum |difference| between two desired states over all joints and quantities.
inline double maxDiff(const DesiredJointState& a, const DesiredJointState& b) {
  return std::max(
      {(a.q - b.q).cwiseAbs().maxCoeff(), (a.dq - b.dq).cwiseAbs().maxCoeff(), (a.ddq - b.ddq).cwiseAbs().maxCoeff()});
}

// A three-joint follower (20 points at most) with its buffer and desired state, as the follower tests use it.
class FollowerFixture : public ::testing::Test {
 protected:
  FollowerConfig cfg = makeConfig(3, 20);
  TrajectoryFollower f{cfg};
  TrajectoryBuffer buf = f.makeBuffer();
  DesiredJointState d = f.makeDesired();

  // Validates and hands `jt` to the follower at time t [s], expecting `expect`; id 0 keeps the buffer's.
  void send(const JointTrajectory& jt, double t, CommandStatus expect = CommandStatus::kAccepted,
            std::uint64_t id = 0) {
    const Validation v = f.prepare(jt, buf);
    ASSERT_TRUE(v.ok) << v.reason;
    if (id != 0) buf.id = id;
    ASSERT_EQ(f.setTrajectory(buf, t), expect) << f.lastRejection();
  }
  // A moving trajectory A: all joints from 0 to (1, −1, 0.5) and back, quintic.
  JointTrajectory trajectoryA() const {
    return makeTrajectory(cfg, {1.0, 2.0}, {{1.0, -1.0, 0.5}, {0.0, 0.0, 0.0}}, true, true);
  }
};

}  // namespace compliant::test
