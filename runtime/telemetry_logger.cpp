#include "compliant/runtime/telemetry_logger.hpp"

#include <chrono>

namespace compliant {

TelemetryLogger::TelemetryLogger(ControlLoop& loop, const std::string& csv_path, std::string fault_prefix,
                                 double poll_period)
    : loop_(&loop),
      out_(csv_path),
      fault_prefix_(std::move(fault_prefix)),
      poll_period_(poll_period),
      arm_names_(loop.armNames()) {
  if (!out_) throw RuntimeError("TelemetryLogger: cannot open '" + csv_path + "' for writing");
  out_.precision(10);
  writeCsvHeader(out_, arm_names_, loop.armDofs());
}

TelemetryLogger::~TelemetryLogger() { stop(); }

void TelemetryLogger::start() {
  if (thread_.joinable()) return;
  stop_.store(false);
  thread_ = std::thread([this] {
    while (!stop_.load(std::memory_order_relaxed)) {
      if (drain() == 0) std::this_thread::sleep_for(std::chrono::duration<double>(poll_period_));
    }
    drain();
  });
}

void TelemetryLogger::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  out_.flush();
}

std::size_t TelemetryLogger::drain() {
  std::size_t n = 0;
  auto& ring = loop_->telemetry();
  while (const CycleSample* s = ring.front()) {
    writeCsvRow(out_, *s);
    ring.pop();
    ++n;
  }
  rows_.fetch_add(n, std::memory_order_relaxed);
  if (!fault_prefix_.empty()) {
    FaultReport report;
    while (loop_->takeFaultReport(report)) {
      std::ofstream f(fault_prefix_ + std::to_string(report.cycle) + ".csv");
      f.precision(10);
      writeFaultReportCsv(f, report, arm_names_);
      fault_files_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  return n;
}

}  // namespace compliant
