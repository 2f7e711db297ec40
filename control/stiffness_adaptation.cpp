#include "compliant/control/stiffness_adaptation.hpp"

#include <algorithm>
#include <cmath>

#include "compliant/core/error.hpp"

namespace compliant {

namespace {

// RBJ band-pass (0 dB at the centre), Q = 1/√2, by the bilinear transform at `period`.
template <class Biquad>
Biquad bandPass(double centre_hz, double period) {
  const double w = 2.0 * M_PI * centre_hz * period;
  const double alpha = std::sin(w) * std::sqrt(0.5);  // sin(w) / (2Q)
  const double a0 = 1.0 + alpha;
  Biquad f;
  f.b0 = alpha / a0;
  f.b1 = 0.0;
  f.b2 = -alpha / a0;
  f.a1 = -2.0 * std::cos(w) / a0;
  f.a2 = (1.0 - alpha) / a0;
  return f;
}

}  // namespace

StiffnessAdaptation::StiffnessAdaptation(const Eigen::VectorXd& initial, double min, double max, double period)
    : min_(min),
      max_(max),
      low_band_(static_cast<std::size_t>(initial.size())),
      high_band_(static_cast<std::size_t>(initial.size())),
      current_(initial),
      target_(initial),
      hold_(Eigen::VectorXd::Zero(initial.size())) {
  if (!(min > 0.0) || !(max >= min) || !std::isfinite(max))
    throw InvalidArgument("joint_stiffness_min/max: expected 0 < min <= max < inf");
  if (!(period > 0.0) || !(kHighHz * period < 0.5))
    throw InvalidArgument("joint_stiffness_adaptation: its bands need a nominal period below 1/320 s");
  for (Eigen::Index i = 0; i < initial.size(); ++i)
    if (!(initial[i] >= min && initial[i] <= max))
      throw InvalidArgument("joint_stiffness_adaptation: joint_stiffness must lie in [joint_stiffness_min, _max]");
  low_ = bandPass<Biquad>(kLowHz, period);
  high_ = bandPass<Biquad>(kHighHz, period);
}

double StiffnessAdaptation::Section::run(const Biquad& f, double x) {
  const double y = f.b0 * x + f.b1 * x1 + f.b2 * x2 - f.a1 * y1 - f.a2 * y2;
  x2 = x1;
  x1 = x;
  y2 = y1;
  y1 = y;
  return y;
}

double StiffnessAdaptation::Band::step(const Biquad& f, double x, double rms_a, double threshold, double dt) {
  const double y = second.run(f, first.run(f, x));
  power = rms_a * power + (1.0 - rms_a) * y * y;
  above = power > threshold * threshold ? above + dt : 0.0;
  return above;
}

void StiffnessAdaptation::reset(const Eigen::VectorXd& tau_link) {
  for (Eigen::Index i = 0; i < tau_link.size(); ++i) {
    for (Band* b : {&low_band_[static_cast<std::size_t>(i)], &high_band_[static_cast<std::size_t>(i)]}) {
      *b = Band{};
      b->first.x1 = b->first.x2 = tau_link[i];  // at rest on τ_link: the output is 0
    }
  }
  hold_.setZero();
  target_ = current_;
}

const Eigen::VectorXd& StiffnessAdaptation::update(const Eigen::VectorXd& tau_link, double dt) {
  const double rms_a = std::exp(-dt / kRmsTau);
  const double glide = std::pow(2.0, std::min(dt, kGlide) / kGlide);
  for (Eigen::Index i = 0; i < current_.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const bool softer = low_band_[k].step(low_, tau_link[i], rms_a, kLowThreshold, dt) >= kSustain;
    const bool stiffer = high_band_[k].step(high_, tau_link[i], rms_a, kHighThreshold, dt) >= kSustain;
    if (hold_[i] > 0.0) {
      hold_[i] = std::max(0.0, hold_[i] - dt);
    } else if (softer || stiffer) {
      // Both at once (broadband ringing): the band with more power says which side K̂ is off.
      const bool down = softer && (!stiffer || low_band_[k].power > high_band_[k].power);
      const double next = std::clamp(down ? target_[i] / 2.0 : target_[i] * 2.0, min_, max_);
      if (next != target_[i]) ++moves_;
      target_[i] = next;
      hold_[i] = kHoldOff;
      low_band_[k].above = high_band_[k].above = 0.0;
    }
    current_[i] = current_[i] < target_[i] ? std::min(target_[i], current_[i] * glide)
                                           : std::max(target_[i], current_[i] / glide);
  }
  return current_;
}

}  // namespace compliant
