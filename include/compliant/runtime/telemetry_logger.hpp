// TelemetryLogger: the non-real-time end of the loop's telemetry ring and fault log. A thread that
// drains ControlLoop::telemetry() into a CSV file (polling; the loop never waits for it) and writes each
// fault report to "<fault_prefix><cycle>.csv". When the logger falls behind, the loop drops samples and
// counts them (ControlLoop::telemetryDropped()); the logger never blocks the loop.
#pragma once

#include <atomic>
#include <cstdint>
#include <fstream>
#include <string>
#include <thread>

#include "compliant/runtime/control_loop.hpp"

namespace compliant {

class TelemetryLogger {
 public:
  // Opens `csv_path` (throws RuntimeError if it cannot) and writes the header. An empty fault_prefix
  // means fault reports are left for someone else to take.
  TelemetryLogger(ControlLoop& loop, const std::string& csv_path, std::string fault_prefix = "",
                  double poll_period = 0.002);
  ~TelemetryLogger();
  TelemetryLogger(const TelemetryLogger&) = delete;
  TelemetryLogger& operator=(const TelemetryLogger&) = delete;

  void start();
  // Stops the thread after draining what the ring holds, and flushes the file.
  void stop();
  // Drains once in the calling thread (for use without start()). Returns the rows written.
  std::size_t drain();

  std::uint64_t rowsWritten() const { return rows_.load(std::memory_order_relaxed); }
  std::uint64_t faultReportsWritten() const { return fault_files_.load(std::memory_order_relaxed); }

 private:
  ControlLoop* loop_;
  std::ofstream out_;
  std::string fault_prefix_;
  double poll_period_;
  std::vector<std::string> arm_names_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> rows_{0}, fault_files_{0};
  std::thread thread_;
};

}  // namespace compliant
