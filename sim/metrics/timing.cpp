// Timing and health over all runs. Wall-clock figures depend on the machine: reported, never asserted.
#include <algorithm>
#include <cmath>

#include "metrics/metric_families.hpp"

namespace compliant {

namespace {

// The p-th percentile (nearest rank) of v, 0 for none.
double percentile(std::vector<float> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p / 100.0 * v.size())) - 1);
  return v[k];
}

}  // namespace

void RunTiming::add(const ScenarioRun::Impl& run) {
  simulated_s_ += static_cast<double>(run.done) * run.s.plant.control_period;
  wall_s_ += run.wall_s;
  double compute_s = 0.0;
  for (float us : run.cycle_us) compute_s += us * 1e-6;
  physics_s_ += run.wall_s - run.hook_s - compute_s;
  controller_us_.insert(controller_us_.end(), run.controller_us.begin(), run.controller_us.end());
  cycle_us_.insert(cycle_us_.end(), run.cycle_us.begin(), run.cycle_us.end());
  ++runs_;
  faults_ += run.loop->stats().controller_faults;
  plant_warnings_ += run.plant->warnings();
}

void RunTiming::appendTo(Metrics& out, double control_period, std::map<std::string, Worse>* worse) const {
  if (worse) {
    for (const char* name : {"controller_us_p50", "controller_us_p99", "cycle_us_p50", "cycle_us_p99",
                             "physics_us_per_cycle", "loop_us_per_cycle", "controller_faults", "plant_warnings"})
      (*worse)[name] = Worse::kHigher;
    (*worse)["realtime_factor"] = Worse::kLower;
    (*worse)["simulated_s"] = Worse::kNeither;
    (*worse)["runs"] = Worse::kNeither;
  }
  const double cycles = simulated_s_ / control_period;
  out.emplace_back("realtime_factor", wall_s_ > 0 ? simulated_s_ / wall_s_ : 0.0);
  out.emplace_back("controller_us_p50", percentile(controller_us_, 50.0));
  out.emplace_back("controller_us_p99", percentile(controller_us_, 99.0));
  out.emplace_back("cycle_us_p50", percentile(cycle_us_, 50.0));
  out.emplace_back("cycle_us_p99", percentile(cycle_us_, 99.0));
  out.emplace_back("physics_us_per_cycle", simulated_s_ > 0 ? physics_s_ / cycles * 1e6 : 0.0);
  out.emplace_back("loop_us_per_cycle", simulated_s_ > 0 ? wall_s_ / cycles * 1e6 : 0.0);
  out.emplace_back("simulated_s", simulated_s_);
  out.emplace_back("runs", static_cast<double>(runs_));
  out.emplace_back("controller_faults", static_cast<double>(faults_));
  out.emplace_back("plant_warnings", static_cast<double>(plant_warnings_));
}

}  // namespace compliant
