#include "compliant/control/sliding_window_integral.hpp"

#include <algorithm>
#include <cmath>

namespace compliant {

SlidingWindowIntegral::SlidingWindowIntegral(Eigen::Index channels, double window, double nominal_dt)
    : window_(window),
      samples_(Eigen::MatrixXd::Zero(channels,
                                     window > 0.0 ? static_cast<Eigen::Index>(std::ceil(window / nominal_dt)) + 1 : 1)),
      periods_(Eigen::VectorXd::Zero(samples_.cols())),
      sum_(Eigen::VectorXd::Zero(channels)) {}

void SlidingWindowIntegral::reset() {
  sum_.setZero();
  head_ = count_ = 0;
  span_ = 0.0;
}

void SlidingWindowIntegral::popOldest() {
  const Eigen::Index oldest = (head_ - count_ + samples_.cols()) % samples_.cols();
  sum_ -= samples_.col(oldest);
  span_ -= periods_[oldest];
  --count_;
}

void SlidingWindowIntegral::push(const Eigen::Ref<const Eigen::VectorXd>& e, double dt) {
  if (window_ <= 0.0) return;
  if (count_ == samples_.cols()) popOldest();
  samples_.col(head_) = e * dt;
  periods_[head_] = dt;
  sum_ += samples_.col(head_);
  span_ += dt;
  head_ = (head_ + 1) % samples_.cols();
  ++count_;
  while (count_ > 1 && span_ > window_ + 1e-12) popOldest();
  if (count_ == 1) {  // a single sample: recompute exactly, which also clears accumulated rounding
    const Eigen::Index last = (head_ - 1 + samples_.cols()) % samples_.cols();
    sum_ = samples_.col(last);
    span_ = periods_[last];
  }
}

}  // namespace compliant
