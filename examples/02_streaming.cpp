// 02 — streaming: a new setpoint every cycle, as a teleoperation device or a policy sends them, then silence.
//
// The left arm of the simulated Frank swings its elbow (J4) with a 0.5 Hz cosine, one setpoint per 1 ms
// cycle through ArmRuntime::sendSetpoint. The runtime's follower re-plans each setpoint as a quintic within
// the joint limits (its q* lags the stream a little) and the compliant law tracks q*. After 2.5 s, with the
// elbow at full speed, the stream stops: the follower brings q* smoothly to rest, and 0.1 s after the last
// setpoint its watchdog marks the stream stale (a new setpoint would resume from there).
//
//     build/examples/example_02_streaming [DATA_DIR]     (DATA_DIR: the source tree, the default, or an
//                                                         installed share/compliant_control)
#include <cmath>
#include <cstdio>

#include "simulated_frank.hpp"

int main(int argc, char** argv) {
  example::SimulatedFrank frank(argc > 1 ? argv[1] : COMPLIANT_SOURCE_DIR, "joint");
  compliant::ArmRuntime& left = *frank.arms[0];
  const double period = frank.period();  // [s]

  // The first cycle holds the arms where they are (the home keyframe); the swing starts from there.
  const Eigen::VectorXd q0 = frank.step().arms[0].q;
  const int elbow = 3;                                   // J4
  const double amplitude = 0.3, omega = 2 * M_PI * 0.5;  // [rad], [rad/s]
  const double stream_end = 2.5;                         // [s] of streaming

  compliant::StreamSetpoint setpoint;  // all 7 joints, with velocities: the follower plans through each point
  setpoint.positions = q0;
  setpoint.velocities = Eigen::VectorXd::Zero(q0.size());
  setpoint.has_velocities = true;

  double sum_sq = 0.0, worst_lag = 0.0;  // q − q* (the law's error), q* − sent (the follower's lag)
  int n_tracked = 0;
  for (int k = 0; k * period < stream_end; ++k) {
    // q = q0 + A·(1 − cos ωt)/2 starts at rest: no jump at the first setpoint.
    const double t = k * period;
    setpoint.positions[elbow] = q0[elbow] + amplitude * 0.5 * (1 - std::cos(omega * t));
    setpoint.velocities[elbow] = amplitude * 0.5 * omega * std::sin(omega * t);
    left.sendSetpoint(setpoint);  // wait-free; the loop applies the latest one in its next cycle
    const compliant::ArmSample& arm = frank.step().arms[0];
    if (t >= 0.5) {  // after the start-up, where the error is still building up
      sum_sq += std::pow(arm.q[elbow] - arm.q_d[elbow], 2);
      worst_lag = std::max(worst_lag, std::abs(arm.q_d[elbow] - setpoint.positions[elbow]));
      ++n_tracked;
    }
  }
  const double last_sent = setpoint.positions[elbow], last_speed = setpoint.velocities[elbow];
  std::printf(
      "streamed %.1f s of a 0.5 Hz, %.1f rad elbow swing: rms q - q* %.2f mrad (the law), "
      "q* within %.1f mrad of the stream (the follower's re-planning)\n",
      stream_end, amplitude, 1e3 * std::sqrt(sum_sq / n_tracked), 1e3 * worst_lag);
  std::printf("stream stopped at t = %.3f s, the last setpoint %.4f rad at %.2f rad/s\n", stream_end, last_sent,
              last_speed);

  // Silence: no more setpoints. Watch the follower's feedback (what a client thread would poll).
  double stale_at = -1.0, rest_at = -1.0;
  compliant::ArmFeedback feedback;
  for (int k = 0; k < 1000; ++k) {
    const compliant::ArmSample& arm = frank.step().arms[0];
    left.pollFeedback(feedback);
    if (stale_at < 0 && feedback.stream_stale) stale_at = feedback.t;
    if (rest_at < 0 && arm.dq_d.norm() == 0.0) rest_at = feedback.t;
  }
  const compliant::ArmSample& arm = frank.loop->lastSample().arms[0];
  std::printf(
      "q* came to rest at t = %.3f s, %.1f mrad past the last setpoint; watchdog: stream stale at "
      "t = %.3f s, follower mode '%s'\n",
      rest_at, 1e3 * (arm.q_d[elbow] - last_sent), stale_at, compliant::toString(feedback.mode));
  std::printf("1 s after the stream stopped the elbow is at %.4f rad, %.2f mrad from q*, moving %.4f rad/s\n",
              arm.q[elbow], 1e3 * (arm.q[elbow] - arm.q_d[elbow]), arm.dq[elbow]);
  return 0;
}
