#include "compliant/runtime/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace compliant {

std::int64_t monotonicNanos() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

double monotonicSeconds() { return static_cast<double>(monotonicNanos()) * 1e-9; }

void sleepUntil(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

namespace {
// Touches `bytes` of the stack so that its pages are mapped (and, after mlockall, locked) before the loop.
void prefaultStack(std::size_t bytes) {
  constexpr std::size_t kChunk = 4096;
  volatile unsigned char chunk[kChunk];
  std::memset(const_cast<unsigned char*>(chunk), 0, kChunk);
  if (bytes > kChunk) prefaultStack(bytes - kChunk);
}
}  // namespace

RealtimeReport prepareRealtimeThread(const RealtimeSettings& settings) {
  RealtimeReport report;
  if (settings.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      report.memory_locked = true;
    } else {
      report.notice += std::string("mlockall(MCL_CURRENT|MCL_FUTURE) refused (") + std::strerror(errno) +
                       "): pages may fault in the loop; raise RLIMIT_MEMLOCK (ulimit -l) or grant CAP_IPC_LOCK. ";
    }
  }
  if (settings.fifo_scheduling) {
    sched_param param{};
    param.sched_priority =
        std::clamp(settings.priority, sched_get_priority_min(SCHED_FIFO), sched_get_priority_max(SCHED_FIFO));
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (err == 0) {
      report.fifo = true;
    } else {
      report.notice += std::string("SCHED_FIFO priority ") + std::to_string(param.sched_priority) + " refused (" +
                       std::strerror(err) +
                       "): the loop runs with normal scheduling; set RLIMIT_RTPRIO (ulimit -r) or grant CAP_SYS_NICE. ";
    }
  }
  if (settings.prefault_stack > 0) prefaultStack(settings.prefault_stack);
  if (!report.notice.empty()) report.notice.pop_back();
  return report;
}

}  // namespace compliant
