// Issue 19 item 4 on the realistic plant (applyPlantPreset(kRealistic): flexible joints, friction, sensor
// effects) with the shipped config: the left elbow (J4) streams a 0.3 rad, 0.5 Hz sine as examples/02 does
// (500 Hz setpoints with velocities, each 0.2 s ahead), and the stream stops with its last setpoint at the
// sine's fastest point. The watchdog's stop keeps q* within the velocity and acceleration limits and brings it
// to rest within the least stopping distance (plus the jerk ramps') of where q* was when the stream went
// stale; the measured arm stays within the velocity limit through the stop and comes to rest within 0.05 rad
// of that point. (Before: the stop's quartic ran 0.75·v²/a_max, 0.066 rad at this speed, past it.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "compliant/runtime/arm_runtime.hpp"
#include "compliant/runtime/control_loop.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "support/frank_plant.hpp"

namespace compliant {
namespace {

TEST(StreamStopOnThePlant, TheStopAfterAStreamStaysWithinTheLimitsAndRestsNearWhereItWentStale) {
  PlantOptions po = test::frankPlantOptions();
  applyPlantPreset(po, PlantPreset::kRealistic);
  po.draw_seed = 1;
  test::FrankPlant frank(po);
  const ControllerSetup setup = loadControllerSetup(test::repoPath("config/frank.yaml"));
  std::vector<std::unique_ptr<CompliantController>> controllers;
  std::vector<std::unique_ptr<ArmRuntime>> arms;
  std::vector<ArmRuntime*> runtimes;
  for (const ArmSetup& a : setup.arms) {
    controllers.push_back(std::make_unique<CompliantController>(a.model, a.options, a.profile(a.initial_profile)));
    arms.push_back(std::make_unique<ArmRuntime>(a.name, *controllers.back(), followerConfigFor(a.model)));
    runtimes.push_back(arms.back().get());
  }
  LoopOptions lo;
  lo.telemetry_decimation = 0;
  ControlLoop loop(*frank.plant, runtimes, lo);
  ArmRuntime& left = *arms[0];
  const Eigen::VectorXd q0 = frank.read()[0].q;
  const int j = 3;  // J4
  const double v_lim = left.follower().config().max_velocity[j], a_max = left.follower().config().max_acceleration[j];
  const double amplitude = 0.3, omega = 2 * M_PI * 0.5, lookahead = 0.2, stop_at = 2.0 - lookahead;  // [rad, rad/s, s]
  StreamSetpoint sp = left.follower().makeSetpoint();
  sp.positions = q0;
  sp.has_velocities = true;
  sp.time_from_start = lookahead;
  double peak_v_d = 0.0, peak_a_d = 0.0, peak_v_stop = 0.0, q_d_stale = 0.0, v_d_stale = 0.0, a_d_stale = 0.0;
  bool stale = false;
  ArmFeedback fb;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * 0.001;
    if (t < stop_at && k % 2 == 0) {
      sp.positions[j] = q0[j] + amplitude * std::sin(omega * (t + lookahead));
      sp.velocities[j] = amplitude * omega * std::cos(omega * (t + lookahead));
      left.sendSetpoint(sp);
    }
    ASSERT_TRUE(loop.cycle());
    left.pollFeedback(fb);
    const DesiredJointState& d = left.desired();
    peak_v_d = std::max(peak_v_d, std::abs(d.dq[j]) / v_lim);
    peak_a_d = std::max(peak_a_d, std::abs(d.ddq[j]) / a_max);
    if (!stale && fb.stream_stale) {
      stale = true;
      q_d_stale = d.q[j];
      v_d_stale = d.dq[j];
      a_d_stale = d.ddq[j];
    }
    if (stale) peak_v_stop = std::max(peak_v_stop, std::abs(frank.read()[0].dq[j]) / v_lim);
  }
  ASSERT_TRUE(stale);
  EXPECT_GT(std::abs(v_d_stale), 0.8) << "stale at speed";
  EXPECT_LE(peak_v_d, 1.0 + 1e-9);
  EXPECT_LE(peak_a_d, 1.0 + 1e-9);
  // The least stopping distance v²/(2·a_max), the jerk ramps' share (a_max reached in 12.5 ms) and what the
  // acceleration at the stale point adds.
  const double jerk = a_max / 0.0125;
  const double a_along = v_d_stale * a_d_stale > 0.0 ? std::abs(a_d_stale) : 0.0;
  const double v_peak = std::abs(v_d_stale) + a_along * a_along / (2 * jerk);
  const double bound = v_peak * a_along / jerk + v_peak * v_peak / (2 * a_max) + v_peak * a_max / (2 * jerk);
  const double q_d_rest = left.desired().q[j];
  EXPECT_LE(std::abs(q_d_rest - q_d_stale), bound + 1e-6);
  EXPECT_LE(std::abs(q_d_rest - q_d_stale), 0.05);
  EXPECT_EQ(left.desired().dq[j], 0.0);
  const JointState s = frank.read()[0];
  EXPECT_LE(peak_v_stop, 1.0) << "measured |dq| through the stop";
  EXPECT_LE(std::abs(s.q[j] - q_d_stale), 0.05) << "the measured arm rests near where the stream went stale";
  EXPECT_LT(std::abs(s.dq[j]), 0.02);
  std::printf(
      "q* stale v %.3f a %.2f; q* rest - q*(stale) %.4f (bound %.4f); q rest - q*(stale) %.4f; peak |dq| "
      "in the stop %.3f of the limit\n",
      v_d_stale, a_d_stale, q_d_rest - q_d_stale, bound, s.q[j] - q_d_stale, peak_v_stop);
}

}  // namespace
}  // namespace compliant
