// SlidingWindowIntegral: ∫_{t−T}^{t} e dt per channel, as a true time integral with the real sample
// periods, over a ring buffer sized at construction. Used by the friction observer's integral term.
#pragma once

#include <Eigen/Core>

namespace compliant {

class SlidingWindowIntegral {
 public:
  // channels: n; window: T [s]; nominal_dt: the expected period [s], which sizes the ring buffer
  // (capacity T / nominal_dt + 1 samples; with shorter periods the window covers the last `capacity`
  // samples instead of the full T).
  SlidingWindowIntegral(Eigen::Index channels, double window, double nominal_dt);

  void reset();
  // Real-time safe: adds e·dt and drops the samples that fell out of the window.
  void push(const Eigen::Ref<const Eigen::VectorXd>& e, double dt);
  // The integral over the window (n) [unit of e · s].
  const Eigen::VectorXd& value() const { return sum_; }
  double span() const { return span_; }  // time covered [s]

 private:
  void popOldest();

  double window_;
  Eigen::MatrixXd samples_;  // n × capacity, each column e·dt
  Eigen::VectorXd periods_;  // capacity, each dt [s]
  Eigen::VectorXd sum_;
  Eigen::Index head_ = 0, count_ = 0;
  double span_ = 0.0;
};

}  // namespace compliant
