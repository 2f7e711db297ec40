#include "compliant/control/gain_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace compliant {

GainSchedule::GainSchedule(const GainSet& initial) : from_(initial), to_(initial), active_(initial) {}

bool GainSchedule::setTarget(const GainSet& target, double ramp_time) {
  if (!target.sameShape(active_) || !std::isfinite(ramp_time) || ramp_time < 0.0) return false;
  from_ = active_;
  to_ = target;
  elapsed_ = 0.0;
  duration_ = ramp_time;
  if (ramp_time == 0.0) active_ = to_;
  return true;
}

void GainSchedule::advance(double dt) {
  if (elapsed_ >= duration_) return;
  elapsed_ = std::min(elapsed_ + dt, duration_);
  const double tau = elapsed_ / duration_;
  interpolate(from_, to_, tau * tau * (3.0 - 2.0 * tau), active_);
}

}  // namespace compliant
