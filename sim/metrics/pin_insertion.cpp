// Pin insertion: outcome per run (depth below the real hole top at the end), contact force, whether the
// spiral search ran, and the tool's tracking error per axis in the RMSE window (the paper's Table I).
#include <iomanip>
#include <sstream>

#include "metrics/metric_families.hpp"

namespace compliant {

void addWindowRmseCm(const ScenarioRun::Impl& run, int ai, double w0, double w1, MetricSet& out) {
  Eigen::Vector3d e2 = Eigen::Vector3d::Zero();  // Σ per axis [cm²]
  double n = 0;
  for (const Sample& r : run.samples) {
    if (r.t < w0 || r.t > w1) continue;
    const Eigen::Vector3d e = (r.arm[ai].p - r.arm[ai].p_des) * 100.0;  // [cm]
    e2 += e.cwiseAbs2();
    n += 1;
  }
  out.addSquares("rmse_cm_x", e2.x(), n);
  out.addSquares("rmse_cm_y", e2.y(), n);
  out.addSquares("rmse_cm_z", e2.z(), n);
}

void pinInsertionMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes) {
  const Scenario& s = run.s;
  if (!s.has_pin_insertion) return;
  const int ai = run.armIndex(s.pin.arm);
  addWindowRmseCm(run, ai, s.rmse_window_start, s.rmse_window_start + s.rmse_window_length, out);

  const double depth = run.samples.empty() ? 0.0 : run.samples.back().tip_depth;  // [m]
  const bool success = depth > s.pin.success_depth_mm * 1e-3;
  const double depth_mm = std::max(0.0, depth) * 1e3;
  out.add("success_rate", OverRuns::kMean, Worse::kLower, success ? 1.0 : 0.0);
  out.add("insertion_depth_mm", OverRuns::kMean, Worse::kLower, depth_mm);
  out.add("min_insertion_depth_mm", OverRuns::kMin, depth_mm);
  out.add("max_contact_force_n", OverRuns::kMax, run.max_force);
  out.add("searches", OverRuns::kSum, run.pin->searched() ? 1.0 : 0.0);

  std::ostringstream note;
  note << "run " << run.index << ": " << (success ? "inserted" : "NOT inserted") << ", depth " << std::setprecision(3)
       << depth * 1e3 << " mm, phase " << run.pin->phase()
       << (run.pin->searched() ? ", spiral search used" : ", no search needed") << ", contact at "
       << (run.real_hole_z - run.pin->contactHeight()) * 1e3 << " mm below the hole top";
  notes.push_back(note.str());
}

}  // namespace compliant
