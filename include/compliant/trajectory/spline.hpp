// Scalar polynomial segments for one joint: linear, cubic (Hermite) and quintic, chosen by what the
// trajectory points carry (positions only / + velocities / + accelerations), as the ROS
// JointTrajectoryController does. All functions here are pure, real-time safe (no allocation, no throw).
//
// Continuity promised at the knots of a trajectory built from these segments:
//   linear  -> C0 (position continuous, velocity steps at the knots),
//   cubic   -> C1 (position and velocity continuous, acceleration steps),
//   quintic -> C2 (position, velocity and acceleration continuous).
#pragma once

#include <array>

namespace compliant {

enum class SplineKind { kLinear, kCubic, kQuintic };

const char* toString(SplineKind kind);

// State of one joint at one instant: position [rad or m], velocity [rad/s or m/s], acceleration
// [rad/s² or m/s²].
struct KnotState {
  double p = 0.0;
  double v = 0.0;
  double a = 0.0;
};

// p(τ) = c[0] + c[1] τ + … + c[5] τ⁵ for local time τ ∈ [0, duration] [s].
struct Polynomial {
  std::array<double, 6> c{};
  double duration = 0.0;  // [s], ≥ 0

  // Evaluates at local time tau [s]. tau is clamped to [0, duration]; past the end the position is
  // p(duration) with the end velocity and acceleration of the polynomial (callers that need rest
  // beyond the end ask for it explicitly, see evaluateHeld).
  KnotState evaluate(double tau) const;
  // Like evaluate, but for tau ≥ duration returns {p(duration), 0, 0}: a hold at the end position.
  KnotState evaluateHeld(double tau) const;
};

// A constant polynomial holding position p (duration 0).
Polynomial holdPolynomial(double p);

// Fits the segment from `start` to `end` over `duration` [s] by kind:
//   kLinear:  matches start.p and end.p (velocity is the constant slope, acceleration 0);
//   kCubic:   matches p and v at both ends;
//   kQuintic: matches p, v and a at both ends.
// duration ≤ 0 (a degenerate segment) yields a hold at end.p.
Polynomial fitSegment(SplineKind kind, const KnotState& start, const KnotState& end, double duration);

// Peak |velocity| and |acceleration| of `poly` over [0, duration], sampled at samples + 1 evenly spaced
// instants (the ends included). The limit checks of trajectories, joins and streamed setpoints use it.
struct SplinePeaks {
  double velocity = 0.0;      // [rad/s or m/s]
  double acceleration = 0.0;  // [rad/s² or m/s²]
};
SplinePeaks splinePeaks(const Polynomial& poly, int samples);

// A stop to rest over `duration` [s] from `start`, continuous in p, v and a at τ = 0 and ending with
// v = a = 0. The velocity follows the cubic Hermite curve from (start.v, start.a) to (0, 0), so the
// position is a quartic ending at start.p + start.v·T/2 + start.a·T²/12. duration ≤ 0 yields a hold at
// start.p.
Polynomial fitStopToRest(const KnotState& start, double duration);

// The shortest duration [s] of fitStopToRest(start, T) whose peak |acceleration| stays within
// max(max_acceleration, |start.a| + max_acceleration/2) and that is at least min_duration:
// T = max(min_duration, 1.5·|v| / max(a_max − |a|, a_max/2)). max_acceleration [rad/s²] must be > 0.
double stopDuration(const KnotState& start, double max_acceleration, double min_duration);

// A stop to rest in up to three phases of constant jerk (the acceleration ramps to a deceleration plateau,
// holds it, ramps back to 0 as the velocity reaches 0): close to the shortest stop the limits allow. From
// (v0, a0) it keeps |v| ≤ max(v_max, |v0|) and |a| ≤ max(a_max, |a0|), and travels v0²/(2·a_max) plus
// about |v0|·a_max/(2·jerk) beyond the bang-bang minimum. Continuous in p, v and a; the jerk steps.
// Plain data, no allocation; an empty profile (duration 0) holds start.p.
struct StopProfile {
  KnotState start;
  std::array<double, 3> phase{};  // [s] durations of the constant-jerk phases
  std::array<double, 3> jerk{};   // [rad/s³ or m/s³] of each phase

  double duration() const { return phase[0] + phase[1] + phase[2]; }
  // State at local time tau [s] from the start; for tau ≥ duration(): the end position at rest (v = a = 0).
  KnotState evaluateHeld(double tau) const;
};

// A profile that holds position p.
StopProfile holdProfile(double p);

// The stop to rest from `start` with the deceleration plateau at a_max (lower when the velocity is too small
// to reach it) and ramps of jerk `jerk` [rad/s³] (> 0; raised where a ramp would carry the velocity past
// v_max, or past 0 when start decelerates already). v_max, a_max > 0 [rad/s, rad/s²].
StopProfile planStopToRest(const KnotState& start, double v_max, double a_max, double jerk);

}  // namespace compliant
