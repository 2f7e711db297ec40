// Holds: how still an arm stays that holds its start pose, in a scenario with nothing else happening (every
// target `hold`, no disturbance, obstacle, pin insertion or schedule). A compliant arm on a plant that is not
// the controller's model rests off its target (gravity-model and sensor errors over soft springs); what it
// must not do is move once it rests. From t_hold = max(settle_time, 2 s) on, per arm:
//   <arm>_hold_drift_mrad  max over joints of |q(t_end) − q(t_hold)| [mrad]             (max over runs)
//   <arm>_hold_excursion_mrad  max over joints and time of |q(t) − q(t_hold)| [mrad]    (max)
//   <arm>_slip_events      1-s windows (from t_hold) in which some joint moved (max − min) more than
//                          0.5 mrad: a stick/slip jump or a creep of 0.5 mrad/s            (max)
//   <arm>_rest_error_rad   max over joints of |q − q*| at the end [rad]                  (max)
#include <algorithm>
#include <cmath>

#include "metrics/metric_families.hpp"

namespace compliant {

namespace {
constexpr double kMinHoldStart = 2.0;  // [s]: the start transient (gains ramping in, springs settling)
constexpr double kWindow = 1.0;        // [s]
constexpr double kSlipRad = 0.5e-3;    // [rad] within one window
}  // namespace

void holdMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes&) {
  const Scenario& s = run.s;
  if (!s.disturbances.empty() || s.has_obstacle || s.has_pin_insertion || s.has_pin_pick || !s.schedule.empty()) return;
  const double t_hold = std::max(s.settle_time, kMinHoldStart);
  if (run.samples.empty() || run.samples.back().t < t_hold + kWindow) return;
  for (std::size_t i = 0; i < run.recordedArms(); ++i) {
    if (run.arms[i].spec.kind != TargetKind::kHold) continue;
    const Sample* start = nullptr;
    SimArmVector lo, hi;  // the current window's range per joint [rad]
    double window_end = 0.0, excursion = 0.0;
    int slips = 0;
    const auto closeWindow = [&] {
      if ((hi - lo).maxCoeff() > kSlipRad) ++slips;
    };
    for (const Sample& r : run.samples) {
      if (r.t < t_hold) continue;
      const SimArmVector& q = r.arm[i].q;
      if (!start) {
        start = &r;
        lo = hi = q;
        window_end = r.t + kWindow;
      } else if (r.t >= window_end) {
        closeWindow();
        lo = hi = q;
        window_end += kWindow;
      }
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      excursion = std::max(excursion, (q - start->arm[i].q).cwiseAbs().maxCoeff());
    }
    if (run.samples.back().t + 0.5 * run.s.plant.control_period >= window_end) closeWindow();  // a full last one
    const ArmRecord& end = run.samples.back().arm[i];
    const std::string& a = run.arms[i].name;
    out.add(a + "_hold_drift_mrad", OverRuns::kMax, Worse::kHigher,
            1e3 * (end.q - start->arm[i].q).cwiseAbs().maxCoeff());
    out.add(a + "_hold_excursion_mrad", OverRuns::kMax, Worse::kHigher, 1e3 * excursion);
    out.add(a + "_slip_events", OverRuns::kMax, Worse::kHigher, slips);
    out.add(a + "_rest_error_rad", OverRuns::kMax, Worse::kHigher, (end.q - end.q_des).cwiseAbs().maxCoeff());
  }
}

}  // namespace compliant
