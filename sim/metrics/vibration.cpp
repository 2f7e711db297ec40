// Vibration: fast_torque_rms_nm, the RMS of the joint-torque sensor signal τ_J above 10 Hz, over every joint
// of the recorded arms. A sustained oscillation (a ringing joint spring, a limit cycle of the observer) shows
// here; the tracking itself (≤ a few Hz) and the gravity load do not.
//
// Each joint's τ_J series (one sample per cycle) goes through a second-order Butterworth high-pass at 10 Hz
// (bilinear transform at the control period), forward and then backward (zero phase, fourth order in
// effect); the first and last 0.5 s of the run are left out (the filter's start and end transients, and the
// run's own start). Pooled over runs.
//
// rate_limited_cycles: how many cycles the torque-rate limiter shaped an arm's command, summed over arms and
// runs. The limiter is a guard: a command that needs it in free motion is the defect (issue 19, issue 20):
// rate_limited_free_cycles counts those of them in free motion (nothing touched the arms for 0.1 s).
// stiffness_moves: how often the controllers' joint-stiffness estimate moved (joint_stiffness_adaptation),
// with the estimate each arm ended with in the notes.
#include <cmath>
#include <sstream>
#include <vector>

#include "metrics/metric_families.hpp"

namespace compliant {

namespace {

constexpr double kCutoffHz = 10.0;
constexpr double kEdgeS = 0.5;      // left out at either end [s]
constexpr double kFreeAfter = 0.1;  // [s] after a contact before the motion counts as free again

struct Biquad {
  double b0, b1, b2, a1, a2;  // y = b0 x + b1 x1 + b2 x2 − a1 y1 − a2 y2
};

Biquad butterworthHighPass(double fc, double dt) {
  const double k = std::tan(M_PI * fc * dt);
  const double q = 1.0 / std::sqrt(2.0);
  const double norm = 1.0 / (1.0 + k / q + k * k);
  Biquad f;
  f.b0 = norm;
  f.b1 = -2.0 * norm;
  f.b2 = norm;
  f.a1 = 2.0 * (k * k - 1.0) * norm;
  f.a2 = (1.0 - k / q + k * k) * norm;
  return f;
}

// In place, forward then backward.
void filtFilt(const Biquad& f, std::vector<double>& x) {
  const auto pass = [&f](std::vector<double>& v, bool forward) {
    double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
    const std::size_t n = v.size();
    if (n == 0) return;
    // Start from the first sample as a steady state (a high-pass settles at 0 for a constant input).
    x1 = x2 = forward ? v.front() : v.back();
    for (std::size_t i = 0; i < n; ++i) {
      double& xi = v[forward ? i : n - 1 - i];
      const double y = f.b0 * xi + f.b1 * x1 + f.b2 * x2 - f.a1 * y1 - f.a2 * y2;
      x2 = x1;
      x1 = xi;
      y2 = y1;
      y1 = y;
      xi = y;
    }
  };
  pass(x, true);
  pass(x, false);
}

}  // namespace

void vibrationMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes) {
  double rate_limited = 0.0, free = 0.0, last_touch = -1e9;
  for (const Sample& r : run.samples) {
    rate_limited += r.rate_limited;
    // Free motion: for kFreeAfter s nothing has touched the pin or the obstacle and no disturbance has pushed
    // (the plant's truth; the command still answers a contact for a few cycles after it ends).
    if (r.contact.squaredNorm() > 0.0 || r.applied.squaredNorm() > 0.0 || r.obstacle.squaredNorm() > 0.0)
      last_touch = r.t;
    if (r.t - last_touch > kFreeAfter) free += r.rate_limited;
  }
  out.add("rate_limited_cycles", OverRuns::kSum, rate_limited);
  out.add("rate_limited_free_cycles", OverRuns::kSum, free);
  double moves = 0.0;
  for (const auto& a : run.arms) {
    if (!a.controller->options().joint_stiffness_adaptation) continue;
    moves += a.controller->stiffnessMoves();
    if (a.controller->stiffnessMoves() == 0) continue;
    std::ostringstream note;
    note << a.name << ": joint stiffness estimate ended at [" << a.controller->jointStiffness().transpose()
         << "] N·m/rad";
    notes.push_back(note.str());
  }
  out.add("stiffness_moves", OverRuns::kSum, moves);
  const std::size_t n = run.samples.size();
  const double dt = run.s.plant.control_period;
  const std::size_t edge = static_cast<std::size_t>(kEdgeS / dt);
  if (n <= 2 * edge + 1 || run.recordedArms() == 0) return;
  const Biquad f = butterworthHighPass(kCutoffHz, dt);
  std::vector<double> x(n);
  double sum2 = 0.0, count = 0.0;
  for (std::size_t i = 0; i < run.recordedArms(); ++i) {
    for (int j = 0; j < kSimArmJoints; ++j) {
      for (std::size_t k = 0; k < n; ++k) x[k] = run.samples[k].arm[i].tau_J[j];
      filtFilt(f, x);
      for (std::size_t k = edge; k + edge < n; ++k) sum2 += x[k] * x[k];
      count += static_cast<double>(n - 2 * edge);
    }
  }
  out.addSquares("fast_torque_rms_nm", sum2, count);
}

}  // namespace compliant
