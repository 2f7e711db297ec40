// StiffnessAdaptation: the joint stiffness K̂ the motor-angle estimate θ = q + K̂⁻¹·τ_link assumes, corrected
// online when a joint rings (ControllerOptions::joint_stiffness_adaptation; docs/flexible_joints.md).
//
// Why. A Gen3 reports only the link angle; the friction observer needs the motor's, and the estimate across
// the joint spring is only as good as K̂. Measured on the simulated Frank (20 Hz motor-velocity filter): from
// K_s ≈ K̂ to ~16·K̂, and on a rigid joint, nothing rings; a joint softer than K̂ rings at its spring mode
// (15–20 Hz: K_s 2000 against K̂ 4000), one 30–60× stiffer near its lightly damped spring mode (165–175 Hz:
// K_s 256 000). Which side K̂ is off shows in the frequency, so the correction needs no excitation and no
// model of the link. Per joint, τ_link through a band-pass (RBJ, Q 0.7, applied twice: 40 dB/decade either
// side) around each band's centre, its RMS (a first-order low-pass of the square, kRmsTau):
//   low band  (kLowHz)  RMS above kLowThreshold  for kSustain s  → K̂ ← K̂ / 2  (at least min)
//   high band (kHighHz) RMS above kHighThreshold for kSustain s  → K̂ ← K̂ · 2  (at most max)
// then nothing for kHoldOff s while the joint settles. The low threshold sits well clear of what motion and
// contact put into its band (the largest RMS held for 0.1 s over tracking and pin insertion, K_s 4000 to
// rigid: 0.34 N·m) and below what a soft joint's ringing puts there (≥ 3.5 N·m on the proximal joints). The
// high one is lower than a rigid plant's contact chatter (0.36 N·m): a needless rise there costs nothing, as
// a joint stiffer than K̂ stays quiet up to ~16·K̂, and it catches the stiff joints' ringing early (0.9–1.6
// N·m on J1–J2 at K_s 256 000, before any cycle hits the torque-rate limit). K̂ glides to a new value
// geometrically (a factor 2 per kGlide s), so θ and the K̂⁻¹·g offset move smoothly.
//
// Real-time safe after construction: update() does not allocate, lock or throw.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace compliant {

class StiffnessAdaptation {
 public:
  static constexpr double kLowHz = 18.0, kLowThreshold = 1.5;     // [Hz], [N·m]
  static constexpr double kHighHz = 160.0, kHighThreshold = 0.3;  // [Hz], [N·m]
  static constexpr double kRmsTau = 0.03;                         // [s]
  static constexpr double kSustain = 0.03;                        // [s]
  static constexpr double kHoldOff = 0.15;                        // [s]
  static constexpr double kGlide = 0.03;                          // [s]

  // ---- Non-real-time ---- initial K̂ (n) within 0 < min ≤ K̂ ≤ max < ∞, the nominal period [s] (below
  // 1/(2·kHighHz)). Throws InvalidArgument otherwise.
  StiffnessAdaptation(const Eigen::VectorXd& initial, double min, double max, double period);

  // ---- Real-time safe ----
  // Band filters at rest on τ_link (n), timers cleared; K̂ kept (a restart does not change the robot).
  void reset(const Eigen::VectorXd& tau_link);
  // One cycle of τ_link (n) after a period dt; returns K̂ (n) for this cycle.
  const Eigen::VectorXd& update(const Eigen::VectorXd& tau_link, double dt);
  const Eigen::VectorXd& stiffness() const { return current_; }
  int moves() const { return moves_; }  // how many times a K̂ moved since construction

 private:
  struct Biquad {
    double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
  };
  struct Section {
    double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
    double run(const Biquad& f, double x);
  };
  struct Band {
    Section first, second;
    double power = 0, above = 0;  // RMS², time above the threshold [s]
    // Filters τ_link; returns for how long the RMS has been above `threshold` [s].
    double step(const Biquad& f, double x, double rms_a, double threshold, double dt);
  };

  double min_, max_;
  Biquad low_, high_;
  std::vector<Band> low_band_, high_band_;
  Eigen::VectorXd current_, target_, hold_;  // K̂ now, where it glides to, hold-off left [s]
  int moves_ = 0;
};

}  // namespace compliant
