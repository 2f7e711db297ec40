// GainSchedule: the gains in force, moving smoothly towards a target set. Any change — a new profile, a
// blend value, a single tuned gain — becomes a target reached over a ramp time with a smoothstep
// s(τ) = 3τ² − 2τ³, so the commanded torque has no step and no kink when a ramp starts or ends. A new
// target during a ramp starts a new ramp from the gains in force at that instant.
#pragma once

#include "compliant/control/gains.hpp"

namespace compliant {

class GainSchedule {
 public:
  // Non-real-time: sizes the storage from `initial`, which is also in force at once.
  explicit GainSchedule(const GainSet& initial);

  // Real-time safe. Returns false (and changes nothing) if `target` has another shape or ramp_time < 0
  // or is not finite. ramp_time = 0 applies the target at the next advance().
  bool setTarget(const GainSet& target, double ramp_time);
  // Real-time safe: moves time on by dt [s] and updates active().
  void advance(double dt);

  const GainSet& active() const { return active_; }
  const GainSet& target() const { return to_; }
  bool ramping() const { return elapsed_ < duration_; }

 private:
  GainSet from_, to_, active_;
  double elapsed_ = 0.0;   // [s] since the ramp started
  double duration_ = 0.0;  // [s]
};

}  // namespace compliant
