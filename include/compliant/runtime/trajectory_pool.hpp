// TrajectoryPool: trajectories handed from a non-real-time thread to the loop without allocating or
// freeing anything in the loop. A fixed set of TrajectoryBuffers (all of the follower's shape) is made at
// start-up; buffers travel by index through two SPSC queues:
//
//     non-RT: acquire() ─ fill buffer(i) ─ submit(i) ──ready──▶ RT: takeReady() ─ use ─ release(i)
//        ▲                                                                           │
//        └──────────────────────────────── free ◀────────────────────────────────────┘
//
// The loop only moves indices; a used buffer goes back to the non-RT side, which refills it. Nothing is
// ever destroyed before the pool. Each index carries a sequence number set at submit().
#pragma once

#include "compliant/core/error.hpp"

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "compliant/runtime/spsc_queue.hpp"
#include "compliant/trajectory/trajectory_buffer.hpp"

namespace compliant {

class TrajectoryPool {
 public:
  static constexpr int kNone = -1;

  // ---- Non-real-time ----
  // `count` ≥ 1 buffers shaped like `prototype`. Throws InvalidArgument for count 0.
  TrajectoryPool(std::size_t count, const TrajectoryBuffer& prototype)
      : buffers_(checked(count), prototype), sequence_(count, 0), free_(count), ready_(count) {
    for (std::size_t i = 0; i < count; ++i) free_.push(static_cast<int>(i));
  }
  std::size_t size() const { return buffers_.size(); }

  // ---- Producer (non-real-time) side ----
  // A free buffer's index, or kNone when every buffer is queued or in use by the loop.
  int acquire() {
    int index = kNone;
    free_.pop(index);
    return index;
  }
  TrajectoryBuffer& buffer(int index) { return buffers_[static_cast<std::size_t>(index)]; }
  // Hands buffer `index` (from acquire()) to the loop with sequence number `seq`. Never fails: the ready
  // queue has room for every buffer.
  void submit(int index, std::uint64_t seq) {
    sequence_[static_cast<std::size_t>(index)] = seq;
    ready_.push(index);
  }

  // ---- Consumer (real-time) side: wait-free, no allocation ----
  // The oldest submitted buffer's index, or kNone.
  int takeReady() {
    int index = kNone;
    ready_.pop(index);
    return index;
  }
  const TrajectoryBuffer& ready(int index) const { return buffers_[static_cast<std::size_t>(index)]; }
  std::uint64_t sequence(int index) const { return sequence_[static_cast<std::size_t>(index)]; }
  // Gives buffer `index` back to the producer. Never fails (the free queue has room for every buffer).
  void release(int index) { free_.push(index); }

 private:
  static std::size_t checked(std::size_t count) {
    if (count == 0) throw InvalidArgument("TrajectoryPool: expected at least 1 buffer, got 0");
    return count;
  }
  std::vector<TrajectoryBuffer> buffers_;
  std::vector<std::uint64_t> sequence_;  // written before submit (released by the queue), read after take
  SpscQueue<int> free_;                  // RT → non-RT
  SpscQueue<int> ready_;                 // non-RT → RT
};

}  // namespace compliant
