#include "run_output.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <system_error>

namespace compliant {

double RunReport::value(const std::string& name) const {
  for (const auto& m : metrics)
    if (m.first == name) return m.second;
  throw ScenarioError("metric '" + name + "' was not produced");
}

Worse RunReport::worseOf(const std::string& name) const {
  const auto it = worse.find(name);
  return it == worse.end() ? Worse::kHigher : it->second;
}

bool RunReport::has(const std::string& name) const {
  for (const auto& m : metrics)
    if (m.first == name) return true;
  return false;
}

void writeMetricsJson(const std::string& path, const Metrics& metrics) {
  std::ofstream f(path);
  if (!f) throw ScenarioError("cannot write " + path);
  f << "{\n";
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    f << "  \"" << metrics[i].first << "\": ";
    if (std::isfinite(metrics[i].second)) {
      f << std::setprecision(10) << metrics[i].second;
    } else {
      f << "null";
    }
    f << (i + 1 < metrics.size() ? ",\n" : "\n");
  }
  f << "}\n";
}

RunOutput::RunOutput(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ScenarioError("cannot create " + dir + ": " + ec.message());
  csv_.open(dir + "/log.csv");
  if (!csv_) throw ScenarioError("cannot write " + dir + "/log.csv");
}

void RunOutput::appendLog(const ScenarioRun::Impl& run) {
  constexpr int kN = kSimArmJoints;
  const std::size_t na = run.recordedArms();
  if (!header_written_) {
    csv_ << "run,t,phase";
    for (std::size_t i = 0; i < na; ++i) {
      const std::string& a = run.arms[i].name;
      for (const char* f : {"q_d", "q", "tau", "tau_J"})
        for (int j = 0; j < kN; ++j) csv_ << "," << a << "." << f << "." << j;
      for (const char* f : {"tool_x", "tool_y", "tool_z", "tool_d_x", "tool_d_y", "tool_d_z"})
        csv_ << "," << a << "." << f;
    }
    csv_ << ",contact_fx,contact_fy,contact_fz,f_est_z,applied_fx,applied_fy,applied_fz,dist_x,dist_y,dist_z,tip_"
            "depth";
    csv_ << ",obstacle_fx,obstacle_fy,obstacle_fz";
    for (std::size_t i = 0; i < na; ++i)
      for (const char* f : {"collision", "contact_scale", "residual", "wrench"})
        csv_ << "," << run.arms[i].name << "." << f;
    csv_ << "\n";
    header_written_ = true;
  }
  csv_ << std::setprecision(7);
  for (std::size_t k = 0; k < run.samples.size(); k += static_cast<std::size_t>(run.s.log_decimation)) {
    const Sample& r = run.samples[k];
    csv_ << run.index << "," << r.t << "," << r.phase;
    for (std::size_t i = 0; i < na; ++i) {
      const ArmRecord& a = r.arm[i];
      for (const SimArmVector* v : {&a.q_des, &a.q, &a.tau, &a.tau_J})
        for (int j = 0; j < kN; ++j) csv_ << "," << (*v)[j];
      for (int j = 0; j < 3; ++j) csv_ << "," << a.p[j];
      for (int j = 0; j < 3; ++j) csv_ << "," << a.p_des[j];
    }
    for (int j = 0; j < 3; ++j) csv_ << "," << r.contact[j];
    csv_ << "," << r.fz_est;
    for (int j = 0; j < 3; ++j) csv_ << "," << r.applied[j];
    for (int j = 0; j < 3; ++j) csv_ << "," << r.dist_point[j];
    csv_ << "," << r.tip_depth;
    for (int j = 0; j < 3; ++j) csv_ << "," << r.obstacle[j];
    for (std::size_t i = 0; i < na; ++i)
      csv_ << "," << (r.collision[i] ? 1 : 0) << "," << r.contact_scale[i] << "," << r.residual[i] << ","
           << r.wrench[i];
    csv_ << "\n";
  }
}

void RunOutput::writeSummary(const std::string& dir, const RunReport& report) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ScenarioError("cannot create " + dir + ": " + ec.message());
  writeMetricsJson(dir + "/metrics.json", report.metrics);
  std::ofstream notes(dir + "/notes.txt");
  if (!notes) throw ScenarioError("cannot write " + dir + "/notes.txt");
  for (const auto& n : report.notes) notes << n << "\n";
}

void RunOutput::writeReport(const RunReport& report) const {
  writeMetricsJson(dir_ + "/metrics.json", report.metrics);
  std::ofstream notes(dir_ + "/notes.txt");
  if (!notes) throw ScenarioError("cannot write " + dir_ + "/notes.txt");
  for (const auto& n : report.notes) notes << n << "\n";
}

}  // namespace compliant
