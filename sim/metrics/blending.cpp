// Blending: around every schedule event (from its time to its ramp's end + 0.2 s) the largest torque step
// from one cycle to the next, the largest jump of the tool's tracking error from one cycle to the next,
// and how far that error drifts over the switch (the new profile's own tracking error); per labelled
// segment (from its ramp's end to the next event) the tool RMSE. Over the whole run: the largest torque step
// (rate_limited_cycles, produced by every run, is in vibration.cpp).
#include <algorithm>

#include "metrics/metric_families.hpp"

namespace compliant {

void blendingMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes&) {
  const Scenario& s = run.s;
  if (s.schedule.empty()) return;
  double max_step = 0.0, max_jump = 0.0, max_drift = 0.0;  // [N·m], [m], [m]
  for (std::size_t k = 0; k < s.schedule.size(); ++k) {
    const ScheduleEvent& e = s.schedule[k];
    const double ramp = e.ramp >= 0 ? e.ramp : run.setup.arms.front().options.ramp_time;  // [s]
    const double window_end = e.t + ramp + 0.2;
    const double segment_end = (k + 1 < s.schedule.size()) ? s.schedule[k + 1].t : s.duration;
    Eigen::Vector3d err0[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    Eigen::Vector3d prev_err[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    bool have0 = false, have_prev = false;
    double segment2 = 0, segment_n = 0;
    for (const Sample& r : run.samples) {
      if (r.t >= e.t && r.t <= window_end) {
        if (!have0) {
          for (int i = 0; i < 2; ++i) err0[i] = r.arm[i].p - r.arm[i].p_des;
          have0 = true;
        }
        max_step = std::max(max_step, r.torque_step);
        for (int i = 0; i < 2; ++i) {
          const Eigen::Vector3d err = r.arm[i].p - r.arm[i].p_des;
          max_drift = std::max(max_drift, (err - err0[i]).norm());
          if (have_prev) max_jump = std::max(max_jump, (err - prev_err[i]).norm());
          prev_err[i] = err;
        }
        have_prev = true;
      }
      if (!e.label.empty() && r.t >= e.t + ramp && r.t < segment_end) {
        for (int i = 0; i < 2; ++i) segment2 += (r.arm[i].p - r.arm[i].p_des).squaredNorm();
        segment_n += 2;
      }
    }
    if (!e.label.empty()) out.addSquares("rmse_mm_" + e.label, segment2 * 1e6, segment_n);
  }
  double max_step_whole_run = 0.0;
  for (const Sample& r : run.samples) max_step_whole_run = std::max(max_step_whole_run, r.torque_step);
  out.add("max_torque_step_nm", OverRuns::kMax, max_step);
  out.add("max_torque_step_nm_whole_run", OverRuns::kMax, max_step_whole_run);
  out.add("max_tool_jump_mm", OverRuns::kMax, max_jump * 1e3);
  out.add("max_tool_error_change_mm", OverRuns::kMax, max_drift * 1e3);
}

}  // namespace compliant
