// Collision detection: what the controllers' latches did over a run.
//   false_positives (sum over runs; every scenario): latches of an arm whose contact scale was 1 (no
//     intentional contact declared) and, with an obstacle, before the obstacle was first touched. A latch
//     holds until resetCollision(), which no scenario calls: at most one per arm and run.
//   collision_residual_peak_nm, collision_wrench_peak_n (max; every scenario): the residual band outside
//     declared contact and before any obstacle contact, max_i |r_i| and ‖F̂ linear‖ over both arms — what
//     the thresholds must clear.
//   With an obstacle: detection_latency_ms (max), first contact force > 0 → the first latch of an arm at or
//     after it (∞ if none: no contact, or every arm latched before it); peak_force_n[_<variant>] (max), the largest
//     contact force obstacle ↔ arm; backoff_mm[_<variant>] (min), how far the touching arm's tool ends (last
//     sample) behind where it was at the detection, along its approach (its motion over the 50 ms before the
//     first contact): > 0 backed away (retract), ≈ 0 held (stop), < 0 pushed on (ignore).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "metrics/metric_families.hpp"

namespace compliant {

namespace {
// Time [s] of the first sample with a contact force on the obstacle, +∞ without an obstacle or contact.
double firstObstacleContact(const ScenarioRun::Impl& run) {
  if (run.obstacle_body < 0) return std::numeric_limits<double>::infinity();
  for (const Sample& r : run.samples)
    if (r.obstacle.norm() > 0.0) return r.t;
  return std::numeric_limits<double>::infinity();
}
}  // namespace

void falsePositiveMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes) {
  const double t_contact = firstObstacleContact(run);
  double false_positives = 0, residual = 0, wrench = 0;
  bool was[2] = {false, false};
  for (const Sample& r : run.samples) {
    for (std::size_t i = 0; i < run.recordedArms(); ++i) {
      // Declared contact switches detection off (scale ∞); a finite scale (widened thresholds while holding a
      // part) is still free motion, and a latch there is a false positive.
      const bool undeclared = std::isfinite(r.contact_scale[i]) && r.t < t_contact;
      if (undeclared) {
        residual = std::max(residual, r.residual[i]);
        wrench = std::max(wrench, r.wrench[i]);
      }
      if (r.collision[i] && !was[i] && undeclared) {
        false_positives += 1;
        const CollisionEvent& e = run.arms[i].controller->lastOutput().collision_event;
        std::ostringstream n;
        n << "run " << run.index << ": false positive on the " << run.arms[i].name << " arm at t = " << r.t << " s ("
          << (e.joint >= 0 ? "joint " + std::to_string(e.joint + 1) : std::string(toString(e.kind))) << ", "
          << e.magnitude << " over " << e.threshold << (e.moving ? ", moving set" : ", rest set") << ")";
        notes.push_back(n.str());
      }
      was[i] = r.collision[i];
    }
  }
  out.add("false_positives", OverRuns::kSum, false_positives);
  out.add("collision_residual_peak_nm", OverRuns::kMax, residual);
  out.add("collision_wrench_peak_n", OverRuns::kMax, wrench);
}

void collisionMetrics(const ScenarioRun::Impl& run, MetricSet& out, Notes& notes) {
  if (run.obstacle_body < 0) return;
  const double t_contact = firstObstacleContact(run);
  // Only a latch that happens at or after the contact detects it: an arm latched before (a false positive)
  // stays latched and detects nothing more.
  double t_detect = std::numeric_limits<double>::infinity(), peak = 0;
  bool was[2] = {false, false};
  for (const Sample& r : run.samples) {
    peak = std::max(peak, r.obstacle.norm());
    for (std::size_t i = 0; i < run.recordedArms(); ++i) {
      if (r.collision[i] && !was[i] && r.t + 1e-9 >= t_contact) t_detect = std::min(t_detect, r.t);
      was[i] = r.collision[i];
    }
  }
  const double latency = std::isfinite(t_detect) && std::isfinite(t_contact) ? (t_detect - t_contact) * 1e3
                                                                             : std::numeric_limits<double>::infinity();
  out.add("detection_latency_ms", OverRuns::kMax, latency);
  out.add(run.variant ? "peak_force_n_" + run.variant->name : "peak_force_n", OverRuns::kMax, peak);
  std::ostringstream n;
  n << "run " << run.index << (run.variant ? " (" + run.variant->name + ")" : "")
    << ": first obstacle contact at t = " << t_contact << " s, detected " << latency << " ms later, peak contact force "
    << peak << " N";
  notes.push_back(n.str());
  if (!std::isfinite(t_detect) || run.samples.empty()) return;
  const Sample* before = nullptr;
  const Sample* at_contact = nullptr;
  const Sample* at_detect = nullptr;
  for (const Sample& r : run.samples) {
    if (r.t <= t_contact - 0.05) before = &r;
    if (!at_contact && r.t >= t_contact) at_contact = &r;
    if (!at_detect && r.t >= t_detect) at_detect = &r;
  }
  if (!before || !at_contact || !at_detect) return;
  std::size_t arm = 0;  // the one moving towards the contact
  for (std::size_t i = 1; i < run.recordedArms(); ++i)
    if ((at_contact->arm[i].p - before->arm[i].p).norm() > (at_contact->arm[arm].p - before->arm[arm].p).norm())
      arm = i;
  const Eigen::Vector3d approach = at_contact->arm[arm].p - before->arm[arm].p;
  if (approach.norm() < 1e-6) return;  // not moving into it: no approach direction
  const double backoff = (at_detect->arm[arm].p - run.samples.back().arm[arm].p).dot(approach.normalized());
  out.add(run.variant ? "backoff_mm_" + run.variant->name : "backoff_mm", OverRuns::kMin, backoff * 1e3);
}

}  // namespace compliant
