// Pick and insert (target pin_pick_insert): the paper's Table I and outcome for the experiment as the paper
// ran it. RMSE of the commanded tool position FK(q*) against the measured FK(q), per axis, over the window
// that starts rmse_window_start after the lift-off (the grasp done, the pin leaving its fixture; a run that
// never lifted: after its start) and lasts rmse_window_length (the paper's 24 s), pooled over the runs. An
// insertion succeeds when the tip is success_depth_mm below the real hole's top as the gripper opens (after
// that the released pin drops in by its weight, which says nothing about the arm); contact force: the hole
// block on the pin only (the pads' squeeze and the fixture are not the insertion's), until the gripper opens
// (the released pin's landing on the block is not the arm's force either).
#include <iomanip>
#include <sstream>

#include "metrics/metric_families.hpp"

namespace compliant {

void pinPickMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes) {
  const Scenario& s = run.s;
  if (!s.has_pin_pick || run.pick == nullptr) return;
  const int ai = run.armIndex(s.pin.arm);
  const double lift = run.pick->liftOffTime();
  // A run that never lifted (a fault, a latched collision) keeps a window, from its start: its error counts.
  const double w0 = std::max(lift, 0.0) + s.rmse_window_start, w1 = w0 + s.rmse_window_length;  // [s]
  addWindowRmseCm(run, ai, w0, w1, out);
  const double last = run.samples.empty() ? 0.0 : run.samples.back().t;
  const double depth = std::max(0.0, run.depth_at_release);  // [m]
  const bool success = depth > s.pin.success_depth_mm * 1e-3;
  out.add("success_rate", OverRuns::kMean, Worse::kLower, success ? 1.0 : 0.0);
  out.add("grasp_success_rate", OverRuns::kMean, Worse::kLower, run.grasped == 1 ? 1.0 : 0.0);
  out.add("insertion_depth_mm", OverRuns::kMean, Worse::kLower, depth * 1e3);
  out.add("min_insertion_depth_mm", OverRuns::kMin, depth * 1e3);
  out.add("max_contact_force_n", OverRuns::kMax, run.max_force);
  out.add("searches", OverRuns::kSum, run.pick->searched() ? 1.0 : 0.0);

  std::ostringstream note;
  note << std::setprecision(3) << "run " << run.index << ": "
       << (run.grasped == 1 ? "grasped" : (run.grasped == 0 ? "NOT grasped" : "lift not reached")) << ", "
       << (success ? "inserted" : "NOT inserted") << ", depth at release " << depth * 1e3 << " mm, phase "
       << run.pick->phase() << (run.pick->searched() ? ", spiral search used" : ", no search needed")
       << ", lift-off at " << lift << " s";
  if (run.grasped == 1)
    note << ", tip off the planned grasp by (" << run.grasp_offset.x() * 1e3 << ", " << run.grasp_offset.y() * 1e3
         << ", " << run.grasp_offset.z() * 1e3 << ") mm";
  if (w1 > last + 1e-9) note << ", RMSE WINDOW CUT: the run ends at " << last << " s, before " << w1;
  notes.push_back(note.str());
}

}  // namespace compliant
