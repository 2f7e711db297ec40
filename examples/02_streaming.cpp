// 02 — streaming: setpoints as a teleoperation device or a policy sends them, then silence.
//
// The left arm of the simulated Frank swings its elbow (J4) with a 0.5 Hz cosine, streamed at 100 Hz
// through ArmRuntime::sendSetpoint: each setpoint says where the elbow should be 0.2 s from now
// (time_from_start), with its velocity there. The runtime's follower re-plans a quintic to each one within
// the joint limits, and the compliant law tracks the desired state q* that the follower samples every 1 ms.
// After 2.5 s, with the elbow at full speed, the stream stops. The last plan would carry on for 0.2 s; 0.1 s
// after the last setpoint the follower's watchdog marks the stream stale and stops the arm smoothly from
// where q* is (a new setpoint would resume from there).
//
//     build/examples/example_02_streaming [DATA_DIR]   (the source tree by default, or an installed
//                                                       share/compliant_control)
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "simulated_frank.hpp"

int main(int argc, char** argv) {
  example::SimulatedFrank frank(argc > 1 ? argv[1] : COMPLIANT_SOURCE_DIR, "joint");
  compliant::ArmRuntime& left = *frank.arms[0];

  // The first cycle holds the arms where they are (the home keyframe); the swing starts from there.
  const Eigen::VectorXd q0 = frank.step().arms[0].q;
  const int elbow = 3;                                                                             // J4
  const double amplitude = 0.3, omega = 2 * M_PI * 0.5;                                            // [rad], [rad/s]
  auto swing = [&](double t) { return q0[elbow] + amplitude * 0.5 * (1 - std::cos(omega * t)); };  // from rest
  const int every = 10;                  // cycles between setpoints (100 Hz at 1 kHz)
  const double lookahead = 0.2;          // [s] each setpoint's time_from_start
  const int stream_cycles = 2500;        // 2.5 s of streaming
  const double period = frank.period();  // [s]

  compliant::StreamSetpoint setpoint;  // all 7 joints; the others stay at q0
  setpoint.positions = q0;
  setpoint.velocities = Eigen::VectorXd::Zero(q0.size());
  setpoint.has_velocities = true;
  setpoint.time_from_start = lookahead;

  double sum_sq = 0.0, worst_lag = 0.0;  // q − q* (the law's error), q* − the swing (the follower's)
  int n_tracked = 0;
  double sent_at = 0.0;  // [s] loop time of the cycle that took the last setpoint
  for (int k = 1; k <= stream_cycles; ++k) {
    const double t = k * period;  // the loop time of the coming cycle (the simulated clock starts at 0)
    if ((k - 1) % every == 0) {
      setpoint.positions[elbow] = swing(t + lookahead);
      setpoint.velocities[elbow] = amplitude * 0.5 * omega * std::sin(omega * (t + lookahead));
      left.sendSetpoint(setpoint);  // wait-free; the loop applies the latest one in its next cycle
      sent_at = t;
    }
    const compliant::ArmSample& arm = frank.step().arms[0];
    if (t >= 0.5) {  // after the start-up
      sum_sq += std::pow(arm.q[elbow] - arm.q_d[elbow], 2);
      worst_lag = std::max(worst_lag, std::abs(arm.q_d[elbow] - swing(t)));
      ++n_tracked;
    }
  }
  const double last_sent = setpoint.positions[elbow];
  std::printf(
      "streamed %.1f s of a 0.5 Hz, %.1f rad elbow swing: rms q - q* %.2f mrad (the law), "
      "q* within %.1f mrad of the swing (the follower's re-planning)\n",
      stream_cycles * period, amplitude, 1e3 * std::sqrt(sum_sq / n_tracked), 1e3 * worst_lag);
  std::printf("the last setpoint went out at t = %.3f s: %.4f rad at %.2f rad/s, due at t = %.3f s\n", sent_at,
              last_sent, setpoint.velocities[elbow], sent_at + lookahead);

  // Silence: no more setpoints. Watch the follower's feedback (what a client thread would poll).
  double stale_at = -1.0, rest_at = -1.0;
  compliant::ArmFeedback feedback;
  for (int k = 0; k < 1000; ++k) {
    const compliant::ArmSample& arm = frank.step().arms[0];
    left.pollFeedback(feedback);
    if (stale_at < 0 && feedback.stream_stale) stale_at = feedback.t;
    if (stale_at > 0 && rest_at < 0 && arm.dq_d.norm() == 0.0) rest_at = feedback.t;
  }
  const compliant::ArmSample& arm = frank.loop->lastSample().arms[0];
  std::printf(
      "watchdog: stream stale at t = %.3f s; q* at rest at t = %.3f s, %.1f mrad short of the last setpoint; "
      "follower mode '%s'\n",
      stale_at, rest_at, 1e3 * (last_sent - arm.q_d[elbow]), compliant::toString(feedback.mode));
  std::printf("1 s after the stream stopped the elbow is at %.4f rad, %.2f mrad from q*, moving %.4f rad/s\n",
              arm.q[elbow], 1e3 * (arm.q[elbow] - arm.q_d[elbow]), arm.dq[elbow]);
  return 0;
}
