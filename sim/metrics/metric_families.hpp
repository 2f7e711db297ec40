// The metric families of a scenario, one file each. A family looks at a finished run and records what
// applies to the scenario (nothing otherwise), every value with the rule that combines the runs.
//   tracking.cpp       tool_rmse_mm, joint_rmse_rad (pooled RMS after settle_time), rmse_mm_<variant>
//                      (mean), and the derived observer_rmse_ratio_<pd|pid>
//   pin_insertion.cpp  success_rate, insertion_depth_mm (mean), min_insertion_depth_mm (min),
//                      rmse_cm_<x|y|z> (pooled RMS in the window), max_contact_force_n (max), searches (sum)
//   pin_pick.cpp       the same names for target pin_pick_insert (success judged when the gripper opens, the
//                      force the hole block's only, the window from the lift-off) and grasp_success_rate (mean)
//   pushes.cpp         peaks and return errors of the first disturbance (max), the predicted spring
//                      responses and a mirroring arm's follow error (mean)
//   blending.cpp       torque steps and tool-error jumps around schedule events (max), rate_limited_cycles
//                      (sum), rmse_mm_<label>
//                      (pooled RMS per labelled segment)
//   vibration.cpp      fast_torque_rms_nm: RMS of τ_J above 10 Hz (pooled RMS; every scenario reports it)
//   collision.cpp      false_positives (sum) and the residual band (max) in every scenario; with an obstacle
//                      detection_latency_ms and peak_force_n[_<variant>] (max)
//   hold.cpp           <arm>_hold_drift_mrad, _hold_excursion_mrad, _slip_events, _rest_error_rad (max) of an
//                      arm that holds with nothing else happening
//   timing.cpp         wall-clock figures and health counts over all runs (RunTiming)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "metrics/metric_set.hpp"
#include "scenario_run_state.hpp"

namespace compliant {

using Notes = std::vector<std::string>;
using MetricFamily = void (*)(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes);

void trackingMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes);
void pinInsertionMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes);
// rmse_cm_x/y/z: commanded vs measured tool position of arm `ai` over the samples in [w0, w1] [s], pooled.
void addWindowRmseCm(const ScenarioRun::Impl& run, int ai, double w0, double w1, MetricSet& out);
void pinPickMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes);
void pushMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes);
void blendingMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes);
void vibrationMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes);
void collisionMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes);
void holdMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes);
void falsePositiveMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes);

// Metrics of the combined ones: observer_rmse_ratio_<pd|pid> = rmse_mm_observer_off / rmse_mm_observer_<…>.
void appendObserverRatios(Metrics& combined);

// Wall time and health over all runs: sums over runs, percentiles over every cycle of every run.
class RunTiming {
 public:
  void add(const ScenarioRun::Impl& run);
  // realtime_factor … plant_warnings (sim/scenario_runner.hpp lists them).
  // With `worse`, each one's bad direction goes there (realtime_factor: lower; simulated_s, runs: neither).
  void appendTo(Metrics& out, double control_period, std::map<std::string, Worse>* worse = nullptr) const;

 private:
  std::vector<float> controller_us_, cycle_us_;  // every cycle [µs]
  double simulated_s_ = 0.0, wall_s_ = 0.0, physics_s_ = 0.0;
  std::size_t runs_ = 0;
  std::uint64_t faults_ = 0, plant_warnings_ = 0;
};

}  // namespace compliant
