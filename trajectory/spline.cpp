#include "compliant/trajectory/spline.hpp"

#include <algorithm>
#include <cmath>

namespace compliant {

const char* toString(SplineKind kind) {
  switch (kind) {
    case SplineKind::kLinear: return "linear";
    case SplineKind::kCubic: return "cubic";
    case SplineKind::kQuintic: return "quintic";
  }
  return "unknown";
}

KnotState Polynomial::evaluate(double tau) const {
  const double t = std::min(std::max(tau, 0.0), duration);
  // Horner's scheme for p, v and a.
  KnotState s;
  s.p = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  s.v = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
  s.a = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
  return s;
}

KnotState Polynomial::evaluateHeld(double tau) const {
  if (tau < duration) return evaluate(tau);
  KnotState s = evaluate(duration);
  s.v = 0.0;
  s.a = 0.0;
  return s;
}

Polynomial holdPolynomial(double p) {
  Polynomial poly;
  poly.c[0] = p;
  return poly;
}

Polynomial fitSegment(SplineKind kind, const KnotState& s0, const KnotState& s1, double T) {
  if (!(T > 0.0)) return holdPolynomial(s1.p);
  Polynomial poly;
  poly.duration = T;
  auto& c = poly.c;
  const double dp = s1.p - s0.p;
  switch (kind) {
    case SplineKind::kLinear:
      c[0] = s0.p;
      c[1] = dp / T;
      break;
    case SplineKind::kCubic: {
      const double T2 = T * T;
      c[0] = s0.p;
      c[1] = s0.v;
      c[2] = (3.0 * dp - (2.0 * s0.v + s1.v) * T) / T2;
      c[3] = (-2.0 * dp + (s0.v + s1.v) * T) / (T2 * T);
      break;
    }
    case SplineKind::kQuintic: {
      const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
      c[0] = s0.p;
      c[1] = s0.v;
      c[2] = 0.5 * s0.a;
      c[3] = (20.0 * dp - (8.0 * s1.v + 12.0 * s0.v) * T - (3.0 * s0.a - s1.a) * T2) / (2.0 * T3);
      c[4] = (-30.0 * dp + (14.0 * s1.v + 16.0 * s0.v) * T + (3.0 * s0.a - 2.0 * s1.a) * T2) / (2.0 * T4);
      c[5] = (12.0 * dp - 6.0 * (s1.v + s0.v) * T - (s0.a - s1.a) * T2) / (2.0 * T5);
      break;
    }
  }
  return poly;
}

SplinePeaks splinePeaks(const Polynomial& poly, int samples) {
  SplinePeaks peaks;
  for (int k = 0; k <= samples; ++k) {
    const KnotState s = poly.evaluate(poly.duration * k / samples);
    peaks.velocity = std::max(peaks.velocity, std::abs(s.v));
    peaks.acceleration = std::max(peaks.acceleration, std::abs(s.a));
  }
  return peaks;
}

Polynomial fitStopToRest(const KnotState& s0, double T) {
  if (!(T > 0.0)) return holdPolynomial(s0.p);
  // v(τ) = v0 + a0 τ + b2 τ² + b3 τ³ with v(T) = 0, v'(T) = 0; p = ∫v.
  const double T2 = T * T;
  const double b2 = (-3.0 * s0.v - 2.0 * s0.a * T) / T2;
  const double b3 = (2.0 * s0.v + s0.a * T) / (T2 * T);
  Polynomial poly;
  poly.duration = T;
  poly.c[0] = s0.p;
  poly.c[1] = s0.v;
  poly.c[2] = 0.5 * s0.a;
  poly.c[3] = b2 / 3.0;
  poly.c[4] = b3 / 4.0;
  return poly;
}

double stopDuration(const KnotState& s0, double a_max, double min_duration) {
  const double a_avail = std::max(a_max - std::abs(s0.a), 0.5 * a_max);
  return std::max(min_duration, 1.5 * std::abs(s0.v) / a_avail);
}

namespace {

// Constant-jerk motion from s over tau [s].
KnotState advanceJerk(const KnotState& s, double jerk, double tau) {
  KnotState e;
  e.p = s.p + tau * (s.v + tau * (0.5 * s.a + tau * jerk / 6.0));
  e.v = s.v + tau * (s.a + 0.5 * tau * jerk);
  e.a = s.a + tau * jerk;
  return e;
}

}  // namespace

KnotState StopProfile::evaluateHeld(double tau) const {
  KnotState s = start;
  for (std::size_t i = 0; i < phase.size(); ++i) {
    if (tau < phase[i]) return advanceJerk(s, jerk[i], std::max(tau, 0.0));
    s = advanceJerk(s, jerk[i], phase[i]);
    tau -= phase[i];
  }
  s.v = 0.0;
  s.a = 0.0;
  return s;
}

StopProfile holdProfile(double p) {
  StopProfile prof;
  prof.start.p = p;
  return prof;
}

// Worked in the frame where the motion is positive (v0 > 0, or v0 = 0 with a0 > 0), mirrored back at the end.
// Plateau −A: phase 1 takes a from a0 to −A (|a0 + A| / J), phase 3 from −A to 0 (A / J); phase 2 holds −A
// for whatever velocity the ramps leave, t2 = (v0 + Δv1 − A²/(2J)) / A. With no room for a plateau at a_max
// the ramps meet (t2 = 0) at A = √(J·v0 + a0²/2).
StopProfile planStopToRest(const KnotState& s0, double v_max, double a_max, double jerk) {
  StopProfile prof;
  prof.start = s0;
  if (s0.v == 0.0 && s0.a == 0.0) return prof;
  const double sign = (s0.v > 0.0 || (s0.v == 0.0 && s0.a > 0.0)) ? 1.0 : -1.0;
  const double v0 = sign * s0.v, a0 = sign * s0.a;
  double J = jerk;
  if (a0 > 0.0) {
    // Still accelerating: the ramp down carries v up by a0²/(2J); keep that within v_max (from beyond v_max,
    // ramp out within 1 ms: the velocity grows by at most a0·0.5 ms).
    J = std::max(J, v0 < v_max ? a0 * a0 / (2.0 * (v_max - v0)) : a0 / 1e-3);
  }
  auto set = [&](double t1, double j1, double t2, double t3, double j3) {
    prof.phase = {t1, t2, t3};
    prof.jerk = {sign * j1, 0.0, sign * j3};
  };
  if (a0 < 0.0 && a0 * a0 >= 2.0 * J * v0) {
    // Decelerating hard already: ramping a0 to 0 at J would reverse the motion. Ramp it out softer, so that
    // the velocity reaches 0 with the acceleration.
    const double j1 = a0 * a0 / (2.0 * v0);
    set(-a0 / j1, j1, 0.0, 0.0, 0.0);
    return prof;
  }
  double A = a_max;
  double t1 = std::abs(a0 + A) / J;
  double t2 = (v0 + 0.5 * (a0 - A) * t1 - A * A / (2.0 * J)) / A;
  if (t2 < 0.0) {
    A = std::sqrt(J * v0 + 0.5 * a0 * a0);
    if (a0 < -A) {  // the ramps cannot meet: only the ramp out, as above
      const double j1 = a0 * a0 / (2.0 * v0);
      set(-a0 / j1, j1, 0.0, 0.0, 0.0);
      return prof;
    }
    t1 = (a0 + A) / J;
    t2 = 0.0;
  }
  set(t1, a0 > -A ? -J : J, t2, A / J, J);
  return prof;
}

}  // namespace compliant
