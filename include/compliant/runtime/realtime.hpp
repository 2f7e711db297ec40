// Operating-system plumbing of the real-time loop (Linux/POSIX): the monotonic clock, absolute-time
// sleeping, and the one-time set-up of a real-time thread (SCHED_FIFO, mlockall, a pre-faulted stack).
#pragma once

#include <cstdint>
#include <string>

namespace compliant {

// ---- Real-time safe ----
// CLOCK_MONOTONIC [ns] and [s].
std::int64_t monotonicNanos();
double monotonicSeconds();
// Sleeps until CLOCK_MONOTONIC reaches deadline_ns (clock_nanosleep with TIMER_ABSTIME, retried on EINTR).
// Returns at once if the deadline has passed.
void sleepUntil(std::int64_t deadline_ns);

// ---- Non-real-time: call once in the loop thread before the first cycle ----
struct RealtimeSettings {
  bool lock_memory = true;                  // mlockall(MCL_CURRENT | MCL_FUTURE)
  bool fifo_scheduling = true;              // SCHED_FIFO at `priority` for the calling thread
  int priority = 80;                        // 1..99
  std::size_t prefault_stack = 256 * 1024;  // [bytes] of stack touched so that the loop never page-faults on it
};

struct RealtimeReport {
  bool memory_locked = false;
  bool fifo = false;
  std::string notice;  // empty when everything asked for was granted; otherwise what was not, and why
};

// Applies what the settings ask for to the calling thread; never throws, never exits.
RealtimeReport prepareRealtimeThread(const RealtimeSettings& settings);

}  // namespace compliant
