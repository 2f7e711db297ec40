// The files of a scenario's runs in one directory (non-real-time, between runs; private to sim/):
//   metrics.json  writeMetricsJson (compliant/sim/run_report.hpp)
//   log.csv       every log_decimation-th cycle of every run: joints, torques, tool positions, forces
//   notes.txt     the report's notes, one a line
#pragma once

#include <fstream>
#include <string>

#include "compliant/sim/run_report.hpp"
#include "scenario_run_state.hpp"

namespace compliant {

class RunOutput {
 public:
  // Creates `dir` (and its parents) and opens DIR/log.csv. Throws ScenarioError.
  explicit RunOutput(const std::string& dir);
  void appendLog(const ScenarioRun::Impl& run);     // the header before the first run's rows
  void writeReport(const RunReport& report) const;  // metrics.json, notes.txt
  // The seeds' summary: DIR/metrics.json and DIR/notes.txt (no log; each seed has its own). Throws ScenarioError.
  static void writeSummary(const std::string& dir, const RunReport& report);

 private:
  std::string dir_;
  std::ofstream csv_;
  bool header_written_ = false;
};

}  // namespace compliant
