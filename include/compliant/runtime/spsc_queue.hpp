// SpscQueue<T>: a bounded single-producer single-consumer FIFO, lock-free and wait-free, with storage
// preallocated at construction (every slot a copy of a prototype, so T may hold Eigen vectors of a fixed
// shape: pushing copy-assigns into a slot and allocates nothing).
//
// Either end may be the real-time one: the loop pushes telemetry (and returns used trajectory buffers),
// and pops trajectory-buffer indices. A full queue refuses the push (the caller decides: drop and count,
// or retry on a non-real-time side); it never blocks, never overwrites unread data.
//
// In-place access avoids a second copy of large samples:
//     if (T* slot = q.beginPush()) { fill(*slot); q.commitPush(); } else ++dropped;
//     if (const T* s = q.front())  { use(*s); q.pop(); }
#pragma once

#include "compliant/core/error.hpp"

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace compliant {

template <typename T>
class SpscQueue {
 public:
  // ---- Non-real-time ----
  // Room for `capacity` ≥ 1 elements. Throws InvalidArgument for capacity 0.
  explicit SpscQueue(std::size_t capacity, const T& prototype = T()) : slots_(checked(capacity) + 1, prototype) {}
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  std::size_t capacity() const { return slots_.size() - 1; }

  // ---- Producer side (real-time safe) ----
  // The slot the next push will fill, or nullptr when the queue is full.
  T* beginPush() {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (next(tail) == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (next(tail) == head_cache_) return nullptr;
    }
    return &slots_[tail];
  }
  // Publishes the slot returned by beginPush() (which must not have been nullptr).
  void commitPush() { tail_.store(next(tail_.load(std::memory_order_relaxed)), std::memory_order_release); }
  bool push(const T& value) {
    T* slot = beginPush();
    if (slot == nullptr) return false;
    *slot = value;
    commitPush();
    return true;
  }

  // ---- Consumer side (real-time safe) ----
  // The oldest element, or nullptr when the queue is empty.
  T* front() {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head == tail_cache_) return nullptr;
    }
    return &slots_[head];
  }
  // Removes the element returned by front() (which must not have been nullptr).
  void pop() { head_.store(next(head_.load(std::memory_order_relaxed)), std::memory_order_release); }
  bool pop(T& out) {
    T* slot = front();
    if (slot == nullptr) return false;
    out = *slot;
    pop();
    return true;
  }

  // ---- Either side: a snapshot, exact only when the other side is idle ----
  std::size_t size() const {
    const std::size_t head = head_.load(std::memory_order_acquire);
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    return tail >= head ? tail - head : tail + slots_.size() - head;
  }
  bool empty() const { return size() == 0; }

 private:
  static std::size_t checked(std::size_t capacity) {
    if (capacity == 0) throw InvalidArgument("SpscQueue: capacity must be >= 1, got 0");
    return capacity;
  }
  std::size_t next(std::size_t i) const { return i + 1 == slots_.size() ? 0 : i + 1; }

  std::vector<T> slots_;                          // one slot more than the capacity: head == tail means empty
  alignas(64) std::atomic<std::size_t> head_{0};  // next to pop; written by the consumer
  alignas(64) std::size_t tail_cache_ = 0;        // consumer's view of tail_
  alignas(64) std::atomic<std::size_t> tail_{0};  // next to fill; written by the producer
  alignas(64) std::size_t head_cache_ = 0;        // producer's view of head_
};

}  // namespace compliant
