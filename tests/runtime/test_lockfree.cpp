// LatestValue (triple buffer), SpscQueue and TrajectoryPool: ordering, full / empty, latest-wins,
// and threaded checks that nothing is torn, lost or reordered.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "compliant/runtime/latest_value.hpp"
#include "compliant/runtime/spsc_queue.hpp"
#include "compliant/runtime/trajectory_pool.hpp"

namespace compliant {
namespace {

TEST(LatestValue, NothingToFetchBeforeAPublish) {
  LatestValue<int> box(7);
  EXPECT_FALSE(box.fetch());
  EXPECT_EQ(box.current(), 7);  // the prototype
}

TEST(LatestValue, FetchReturnsTheLatestAndOnlyOnce) {
  LatestValue<int> box(0);
  box.publish(1);
  box.publish(2);
  box.publish(3);
  ASSERT_TRUE(box.fetch());
  EXPECT_EQ(box.current(), 3);  // 1 and 2 were overwritten: a mailbox keeps the latest
  EXPECT_FALSE(box.fetch());
  EXPECT_EQ(box.current(), 3);  // current() stays until something newer arrives
  box.publish(4);
  ASSERT_TRUE(box.fetch());
  EXPECT_EQ(box.current(), 4);
  EXPECT_EQ(box.publishedCount(), 4u);
}

TEST(LatestValue, DraftIsNeverTheConsumersSlot) {
  LatestValue<int> box(0);
  for (int i = 1; i < 20; ++i) {
    box.draft() = i;
    box.publish();
    ASSERT_TRUE(box.fetch());
    EXPECT_NE(&box.draft(), &box.current());
    EXPECT_EQ(box.current(), i);
  }
}

TEST(LatestValue, SlotsKeepThePrototypeShape) {
  LatestValue<Eigen::VectorXd> box(Eigen::VectorXd::Zero(7));
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(box.draft().size(), 7);
    box.draft().setConstant(i);
    box.publish();
    box.fetch();
    EXPECT_EQ(box.current().size(), 7);
  }
}

// A producer publishes arrays whose entries all equal a sequence number; the consumer checks every fetched
// value is whole (no torn read), sequence numbers never go back, and the last one arrives.
TEST(LatestValue, ThreadedNoTornReadsAndTheLastValueArrives) {
  using Block = std::array<std::uint64_t, 64>;
  LatestValue<Block> box(Block{});
  constexpr std::uint64_t kCount = 200000;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t s = 1; s <= kCount; ++s) {
      box.draft().fill(s);
      box.publish();
    }
    done = true;
  });
  std::uint64_t last = 0, torn = 0, backwards = 0, fetched = 0;
  while (true) {
    const bool finished = done.load();
    if (box.fetch()) {
      ++fetched;
      const Block& b = box.current();
      for (std::uint64_t v : b) torn += (v != b[0]);
      backwards += (b[0] <= last);
      last = b[0];
    }
    if (finished && !box.fetch()) break;
  }
  producer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(last, kCount);
  EXPECT_GT(fetched, 0u);
}

TEST(SpscQueue, FifoOrderFullAndEmpty) {
  SpscQueue<int> q(3);
  EXPECT_EQ(q.capacity(), 3u);
  EXPECT_TRUE(q.empty());
  int out = -1;
  EXPECT_FALSE(q.pop(out));
  EXPECT_EQ(q.front(), nullptr);
  EXPECT_TRUE(q.push(1));
  EXPECT_TRUE(q.push(2));
  EXPECT_TRUE(q.push(3));
  EXPECT_FALSE(q.push(4));  // full: refused, nothing overwritten
  EXPECT_EQ(q.beginPush(), nullptr);
  EXPECT_EQ(q.size(), 3u);
  ASSERT_TRUE(q.pop(out));
  EXPECT_EQ(out, 1);
  EXPECT_TRUE(q.push(5));
  for (int expected : {2, 3, 5}) {
    ASSERT_TRUE(q.pop(out));
    EXPECT_EQ(out, expected);
  }
  EXPECT_FALSE(q.pop(out));
}

TEST(SpscQueue, WrapsAroundManyTimes) {
  SpscQueue<int> q(4);
  int next_in = 0, next_out = 0;
  for (int round = 0; round < 100; ++round) {
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(q.push(next_in++));
    int v = 0;
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(q.pop(v));
      ASSERT_EQ(v, next_out++);
    }
  }
}

TEST(SpscQueue, InPlacePushAndFront) {
  SpscQueue<Eigen::VectorXd> q(2, Eigen::VectorXd::Zero(3));
  Eigen::VectorXd* slot = q.beginPush();
  ASSERT_NE(slot, nullptr);
  EXPECT_EQ(slot->size(), 3);
  slot->setConstant(2.5);
  q.commitPush();
  Eigen::VectorXd* f = q.front();
  ASSERT_NE(f, nullptr);
  EXPECT_DOUBLE_EQ((*f)[2], 2.5);
  q.pop();
  EXPECT_TRUE(q.empty());
}

TEST(SpscQueue, ZeroCapacityIsASetUpError) { EXPECT_THROW(SpscQueue<int>(0), compliant::InvalidArgument); }

// Every element arrives exactly once and in order, with a drop count on the producer side.
TEST(SpscQueue, ThreadedOrderAndDropCounting) {
  SpscQueue<std::array<std::uint64_t, 8>> q(64);
  constexpr std::uint64_t kCount = 300000;
  std::uint64_t dropped = 0, pushed = 0;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t s = 1; s <= kCount; ++s) {
      if (auto* slot = q.beginPush()) {
        slot->fill(s);
        q.commitPush();
        ++pushed;
      } else {
        ++dropped;  // as the loop does with telemetry: never wait
      }
    }
    done = true;
  });
  std::uint64_t received = 0, last = 0, torn = 0, disorder = 0;
  while (true) {
    const bool finished = done.load();
    while (auto* s = q.front()) {
      for (auto v : *s) torn += (v != (*s)[0]);
      disorder += ((*s)[0] <= last);
      last = (*s)[0];
      q.pop();
      ++received;
    }
    if (finished && q.empty()) break;
  }
  producer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(disorder, 0u);
  EXPECT_EQ(received, pushed);
  EXPECT_EQ(pushed + dropped, kCount);
}

TEST(TrajectoryPool, BuffersCirculateByIndex) {
  TrajectoryPool pool(3, TrajectoryBuffer(2, 5));
  const int a = pool.acquire(), b = pool.acquire(), c = pool.acquire();
  EXPECT_NE(a, TrajectoryPool::kNone);
  EXPECT_NE(b, TrajectoryPool::kNone);
  EXPECT_NE(c, TrajectoryPool::kNone);
  EXPECT_EQ(pool.acquire(), TrajectoryPool::kNone);  // all three in the producer's hands
  EXPECT_EQ(pool.takeReady(), TrajectoryPool::kNone);
  pool.buffer(a).num_points = 1;
  pool.submit(a, 10);
  pool.submit(c, 11);
  const int first = pool.takeReady();
  EXPECT_EQ(first, a);  // FIFO
  EXPECT_EQ(pool.sequence(first), 10u);
  EXPECT_EQ(pool.ready(first).num_points, 1u);
  EXPECT_EQ(pool.buffer(first).capacity(), 5u);
  EXPECT_EQ(pool.acquire(), TrajectoryPool::kNone);  // a is still held by the consumer
  pool.release(first);
  EXPECT_EQ(pool.acquire(), a);  // back on the producer side, storage reused
  EXPECT_EQ(pool.takeReady(), c);
  EXPECT_EQ(pool.takeReady(), TrajectoryPool::kNone);
  (void)b;
}

}  // namespace
}  // namespace compliant
