// LatestValue<T>: a single-producer single-consumer "latest value" mailbox (a triple buffer).
//
// The producer (non-real-time: a parameter server, a planner, a teleoperation thread) writes into its own
// slot and publishes it; the consumer (the loop) fetches the most recent published slot. Neither side ever
// waits for the other, values are never torn (each side only touches a slot it owns), and intermediate
// values the consumer did not fetch in time are overwritten — a mailbox keeps the latest, not a history.
//
//     producer slot ──publish()──▶ middle slot (+ "fresh" bit) ──fetch()──▶ consumer slot
//
// The three slots are built at construction as copies of a prototype, so T may hold Eigen vectors: a
// copy-assignment between values of the same shape does not allocate, and the consumer side never
// allocates or frees anything. Exactly one producer thread and one consumer thread.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace compliant {

template <typename T>
class LatestValue {
 public:
  // ---- Non-real-time ----
  explicit LatestValue(const T& prototype = T()) : slots_{prototype, prototype, prototype} {}
  LatestValue(const LatestValue&) = delete;
  LatestValue& operator=(const LatestValue&) = delete;

  // ---- Producer side ----
  // The producer's private slot: fill it (it still holds an older value), then publish().
  T& draft() { return slots_[producer_]; }
  // Makes the draft the latest value. Wait-free.
  void publish() {
    const std::uint8_t previous =
        middle_.exchange(static_cast<std::uint8_t>(producer_ | kFresh), std::memory_order_acq_rel);
    producer_ = previous & kIndexMask;
    published_.fetch_add(1, std::memory_order_relaxed);
  }
  // draft() = value; publish().
  void publish(const T& value) {
    draft() = value;
    publish();
  }

  // ---- Consumer side (real-time safe, wait-free) ----
  // If a value was published since the last fetch, makes it current() and returns true.
  bool fetch() {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t previous = middle_.exchange(consumer_, std::memory_order_acq_rel);
    consumer_ = previous & kIndexMask;
    return true;
  }
  // The value fetched last (the prototype before the first fetch).
  const T& current() const { return slots_[consumer_]; }
  T& current() { return slots_[consumer_]; }

  // ---- Either side ----
  std::uint64_t publishedCount() const { return published_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> slots_;
  alignas(64) std::atomic<std::uint8_t> middle_{1};  // index of the middle slot | kFresh
  alignas(64) std::uint8_t producer_ = 0;            // owned by the producer
  alignas(64) std::uint8_t consumer_ = 2;            // owned by the consumer
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace compliant
