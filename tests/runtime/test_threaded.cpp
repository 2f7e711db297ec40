// The hand-over tests of issue 3: a producer sends trajectories, gains, blend values and streamed
// setpoints to both of Frank's arms while the loop runs 10 000 cycles on a simulated clock against
// MockHardware, with a real CompliantController per arm. Proves:
//   * no heap allocation or deallocation in the loop (tests/support's counter: operator new/delete and,
//     outside sanitizer builds, malloc/free, of the loop's thread only);
//   * no torn reads: every published value is self-checking (all its entries derive from its sequence
//     number) and is verified on the consumer side, in the loop, every cycle;
//   * no missed update: sequence numbers seen by the loop only increase, every accepted trajectory
//     arrives (applied or superseded), and after the producer stops the loop holds its last values.
// The same for the collision channel (contact scale, collision reset) with collision monitoring on, while
// events latch, abort goals, refuse trajectories and are reset in the loop.
//
// Each comes twice. SteppedHandOver: one thread sends a round, then steps the loop cycle by cycle
// (ControlLoop::cycle()), so every count — rounds, changes seen, events latched, commands refused — is the
// same on every run and is asserted. ThreadedHandOver: producer and loop free-running in two threads (the
// run ThreadSanitizer watches); it asserts only what the scheduler cannot change — no tearing, nothing
// backwards, the last values arrive, no allocation, every sent command seen or refused with a reason — and
// never how many commands got through in time (on a loaded machine that is the scheduler's choice).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "support/allocation_counter.hpp"
#include "support/frank_rig.hpp"

namespace compliant {
namespace {

using test::frankPosture;
using test::FrankRig;

// ---- The self-checking encodings (the same expressions on both sides: exact equality) ----
double code(std::uint64_t seq) { return 1e-7 * static_cast<double>(seq % 100000); }

GainSet encodeGains(std::uint64_t seq, const GainSet& shape) {
  GainSet g = shape;
  const double c = code(seq);
  g.joint_stiffness.setConstant(20.0 + c);
  g.joint_damping.setConstant(2.0 + c);
  g.task_stiffness = (100.0 + c) * Matrix6d::Identity();
  g.task_damping = (5.0 + c) * Matrix6d::Identity();
  g.observer_gain.setConstant(50.0 + c);
  g.observer_proportional.setConstant(15.0 + c);
  g.observer_integral.setConstant(10.0 + c);
  return g;
}
bool gainsConsistent(const GainCommand& cmd) {
  const double c = code(cmd.seq);
  const GainSet& g = cmd.gains;
  bool ok = (g.joint_stiffness.array() == 20.0 + c).all() && (g.joint_damping.array() == 2.0 + c).all() &&
            (g.observer_gain.array() == 50.0 + c).all() && (g.observer_proportional.array() == 15.0 + c).all() &&
            (g.observer_integral.array() == 10.0 + c).all() && cmd.ramp_time == 0.01 + c;
  for (int r = 0; r < 6; ++r) {
    for (int k = 0; k < 6; ++k) {
      ok = ok && g.task_stiffness(r, k) == (r == k ? 100.0 + c : 0.0) &&
           g.task_damping(r, k) == (r == k ? 5.0 + c : 0.0);
    }
  }
  return ok;
}
double encodeBlend(std::uint64_t seq) { return static_cast<double>(seq % 101) / 100.0; }
double trajectoryPosition(const Eigen::VectorXd& q0, Eigen::Index j, std::size_t k, std::uint64_t seq) {
  return q0[j] + 1e-3 * static_cast<double>(k) + code(seq);
}
double setpointPosition(const Eigen::VectorXd& q0, Eigen::Index j, std::uint64_t seq) { return q0[j] - code(seq); }

constexpr std::size_t kPoints = 3;

struct ArmCheck {
  std::uint64_t gains_seq = 0, blend_seq = 0, setpoint_seq = 0, trajectory_seq = 0;
  long torn = 0, backwards = 0, trajectories = 0, gains_changes = 0, setpoint_changes = 0, blend_changes = 0;
};

struct Checker {
  std::array<ArmCheck, 2> arms;
  Eigen::VectorXd q0 = frankPosture();
  long cycles = 0;
  // Threaded run only: pacing, best effort, so that the two threads interleave finely (nothing asserted
  // depends on it): until cycle 9000 the loop lets the producer complete one round per 10 cycles, spinning
  // with sched_yield (no allocation, no lock), for at most 20 ms per cycle. nullptr: no pacing (stepped).
  const std::atomic<long>* producer_rounds = nullptr;

  static void hook(void* user, const ControlLoop& loop, std::uint64_t cycle) {
    auto* self = static_cast<Checker*>(user);
    ++self->cycles;
    if (self->producer_rounds != nullptr && cycle < 9000) {
      const std::int64_t give_up = monotonicNanos() + 20'000'000;
      while (self->producer_rounds->load(std::memory_order_relaxed) < static_cast<long>(cycle / 10) &&
             monotonicNanos() < give_up) {
        std::this_thread::yield();
      }
    }
    for (std::size_t i = 0; i < 2; ++i) self->checkArm(loop.arm(i), self->arms[i]);
  }

  void checkArm(const ArmRuntime& arm, ArmCheck& c) const {
    const GainCommand& g = arm.receivedGains();
    if (g.seq != 0) {
      c.torn += !gainsConsistent(g);
      c.backwards += g.seq < c.gains_seq;
      c.gains_changes += g.seq != c.gains_seq;
      c.gains_seq = g.seq;
    }
    const BlendCommand& b = arm.receivedBlend();
    if (b.seq != 0) {
      c.torn += !(b.blend == encodeBlend(b.seq) && b.ramp_time == 0.02);
      c.backwards += b.seq < c.blend_seq;
      c.blend_changes += b.seq != c.blend_seq;
      c.blend_seq = b.seq;
    }
    const SetpointCommand& s = arm.receivedSetpoint();
    if (s.seq != 0) {
      bool ok = s.setpoint.has_velocities && s.setpoint.time_from_start == code(s.seq);
      for (Eigen::Index j = 0; j < 7; ++j) {
        ok = ok && s.setpoint.positions[j] == setpointPosition(q0, j, s.seq) && s.setpoint.velocities[j] == code(s.seq);
      }
      c.torn += !ok;
      c.backwards += s.seq < c.setpoint_seq;
      c.setpoint_changes += s.seq != c.setpoint_seq;
      c.setpoint_seq = s.seq;
    }
    if (const TrajectoryBuffer* t = arm.appliedTrajectory()) {
      bool ok = t->validated && t->num_points == kPoints;
      for (std::size_t k = 0; k < t->num_points && k < t->capacity(); ++k) {
        ok = ok && t->time_from_start[static_cast<Eigen::Index>(k)] == 0.05 * static_cast<double>(k + 1);
        for (Eigen::Index j = 0; j < 7; ++j) {
          ok = ok && t->positions(j, static_cast<Eigen::Index>(k)) == trajectoryPosition(q0, j, k, t->id) &&
               t->velocities(j, static_cast<Eigen::Index>(k)) == 0.0;
        }
      }
      c.torn += !ok;
      c.backwards += t->id <= c.trajectory_seq;  // a queue: strictly increasing
      c.trajectory_seq = t->id;
      ++c.trajectories;
    }
  }
};

struct Sent {
  std::uint64_t gains = 0, blend = 0, setpoint = 0, trajectory = 0;
  long trajectories = 0, pool_full = 0, rounds = 0;
  long pool_full_without_reason = 0;
};

// The producer of the hand-over tests: one round sends a trajectory, gains, a blend value and a setpoint to
// each arm. Everything here allocates freely (non-real-time side).
struct HandOverProducer {
  FrankRig& rig;
  std::array<Sent, 2> sent;
  Eigen::VectorXd q0 = frankPosture();
  GainSet shape;
  JointTrajectory traj;
  StreamSetpoint sp;

  explicit HandOverProducer(FrankRig& r)
      : rig(r), shape(r.arms[0]->controller().activeGains()), sp(r.arms[0]->follower().makeSetpoint()) {
    traj.points.resize(kPoints);
    sp.has_velocities = true;
  }

  void round() {
    for (std::size_t i = 0; i < 2; ++i) {
      ArmRuntime& arm = *rig.arms[i];
      Sent& s = sent[i];
      // The sequence number is assigned inside send*(); the encoding needs it beforehand, so every
      // channel of an arm is fed from this one thread and the next number is predicted exactly.
      traj.joint_names = arm.jointNames();
      const std::uint64_t next_traj_seq = std::max({s.gains, s.blend, s.setpoint, s.trajectory}) + 1;
      for (std::size_t k = 0; k < kPoints; ++k) {
        JointTrajectoryPoint& p = traj.points[k];
        p.time_from_start = 0.05 * static_cast<double>(k + 1);
        p.positions.resize(7);
        p.velocities.assign(7, 0.0);
        for (Eigen::Index j = 0; j < 7; ++j)
          p.positions[static_cast<std::size_t>(j)] = trajectoryPosition(q0, j, k, next_traj_seq);
      }
      std::uint64_t seq = 0;
      const Validation v = arm.sendTrajectory(traj, &seq);
      if (v.ok) {
        EXPECT_EQ(seq, next_traj_seq);
        s.trajectory = seq;
        ++s.trajectories;
      } else {
        ++s.pool_full;
        s.pool_full_without_reason += v.reason.empty();
      }
      std::uint64_t next = std::max({s.gains, s.blend, s.setpoint, s.trajectory}) + 1;
      s.gains = arm.sendGains(encodeGains(next, shape), 0.01 + code(next));
      EXPECT_EQ(s.gains, next);
      next = s.gains + 1;
      s.blend = arm.sendBlend(encodeBlend(next), 0.02);
      EXPECT_EQ(s.blend, next);
      next = s.blend + 1;
      for (Eigen::Index j = 0; j < 7; ++j) {
        sp.positions[j] = setpointPosition(q0, j, next);
        sp.velocities[j] = code(next);
      }
      sp.time_from_start = code(next);
      s.setpoint = arm.sendSetpoint(sp);
      EXPECT_EQ(s.setpoint, next);
      ++s.rounds;
    }
  }
};

// What holds however the two threads were scheduled.
void expectHandOverInvariants(const FrankRig& rig, const Checker& checker, const std::array<Sent, 2>& sent,
                              long loop_allocations, long loop_deallocations) {
  if (!test::allocationCountingCoversMalloc()) {
    std::printf("note: sanitizer build: only operator new/delete are counted in the loop thread, not malloc\n");
  }
  EXPECT_EQ(loop_allocations, 0) << "heap allocations in the loop thread";
  EXPECT_EQ(loop_deallocations, 0) << "heap deallocations in the loop thread";
  for (std::size_t i = 0; i < 2; ++i) {
    const ArmCheck& c = checker.arms[i];
    const Sent& s = sent[i];
    const ArmRuntime& arm = *rig.arms[i];
    SCOPED_TRACE(arm.name());
    EXPECT_EQ(c.torn, 0);
    EXPECT_EQ(c.backwards, 0);
    // No missed update: the latest of each mailbox arrived, and every queued trajectory came through.
    EXPECT_EQ(c.gains_seq, s.gains);
    EXPECT_EQ(c.blend_seq, s.blend);
    EXPECT_EQ(c.setpoint_seq, s.setpoint);
    EXPECT_EQ(c.trajectory_seq, s.trajectory);
    EXPECT_EQ(c.trajectories + static_cast<long>(arm.status().trajectories_superseded), s.trajectories);
    EXPECT_EQ(s.pool_full_without_reason, 0) << "a trajectory refused when sent must say why";
    EXPECT_EQ(arm.status().gains_seq, s.gains);
    EXPECT_EQ(arm.status().setpoint_seq, s.setpoint);
    // The changes reached a real controller, which stayed healthy throughout.
    EXPECT_EQ(arm.controller().faultCount(), 0u);
    EXPECT_TRUE(arm.controller().lastOutput().tau.allFinite());
  }
  std::printf(
      "producer rounds %ld / %ld, trajectories sent %ld / %ld (pool full %ld / %ld), "
      "applied %ld / %ld, gains changes seen %ld / %ld\n",
      sent[0].rounds, sent[1].rounds, sent[0].trajectories, sent[1].trajectories, sent[0].pool_full, sent[1].pool_full,
      checker.arms[0].trajectories, checker.arms[1].trajectories, checker.arms[0].gains_changes,
      checker.arms[1].gains_changes);
}

// One thread, the loop stepped cycle by cycle: a producer round every 10 cycles until cycle 9000, then 1050
// cycles without. Every round arrives whole, so the counts are exact.
TEST(SteppedHandOver, TenThousandCyclesEveryRoundArrives) {
  FrankRig rig;
  Checker checker;
  rig.loop->setCycleHook(&Checker::hook, &checker);
  HandOverProducer producer(rig);
  long loop_allocations = 0, loop_deallocations = 0;
  for (long k = 0; k < 10050; ++k) {
    if (k < 9000 && k % 10 == 0) producer.round();
    test::ScopedAllocationCount count;  // the cycle only, not the sends
    ASSERT_TRUE(rig.loop->cycle()) << "cycle " << k;
    loop_allocations += static_cast<long>(count.count());
    loop_deallocations += static_cast<long>(count.frees());
  }
  EXPECT_EQ(rig.loop->cycles(), 10050u);
  EXPECT_EQ(checker.cycles, 10050);
  expectHandOverInvariants(rig, checker, producer.sent, loop_allocations, loop_deallocations);
  for (std::size_t i = 0; i < 2; ++i) {
    const ArmCheck& c = checker.arms[i];
    const Sent& s = producer.sent[i];
    SCOPED_TRACE(rig.arms[i]->name());
    EXPECT_GT(s.rounds, 800) << "the producer hardly ran: the test proves little";
    EXPECT_GT(s.trajectories, 10);
    EXPECT_GT(c.gains_changes, 10);
    // Stepped, each round is taken in the cycle after it was sent: nothing is superseded or overwritten.
    EXPECT_EQ(s.rounds, 900);
    EXPECT_EQ(s.trajectories, 900);
    EXPECT_EQ(s.pool_full, 0);
    EXPECT_EQ(c.trajectories, 900);
    EXPECT_EQ(c.gains_changes, 900);
    EXPECT_EQ(c.blend_changes, 900);
    EXPECT_EQ(c.setpoint_changes, 900);
    EXPECT_EQ(rig.arms[i]->status().trajectories_superseded, 0u);
  }
}

// Two threads, free-running (with best-effort pacing): what ThreadSanitizer watches.
TEST(ThreadedHandOver, TenThousandCyclesWithoutAllocationTearingOrLoss) {
  FrankRig rig;
  Checker checker;
  std::atomic<long> producer_rounds{0};
  checker.producer_rounds = &producer_rounds;
  rig.loop->setCycleHook(&Checker::hook, &checker);
  HandOverProducer producer(rig);

  std::atomic<bool> producer_done{false};
  long loop_allocations = -1, loop_deallocations = -1;
  StopReason first_run = StopReason::kNone;

  std::thread loop_thread([&] {
    test::ScopedAllocationCount count;  // this thread only
    first_run = rig.loop->run(10000);
    while (!producer_done.load(std::memory_order_acquire)) std::this_thread::yield();
    rig.loop->run(50);  // the producer has stopped: its last values must arrive now
    loop_allocations = static_cast<long>(count.count());
    loop_deallocations = static_cast<long>(count.frees());
  });
  std::thread producer_thread([&] {
    while (rig.loop->cycles() < 9000) {
      producer.round();
      producer_rounds.fetch_add(1, std::memory_order_relaxed);
      std::this_thread::yield();  // two shared cores: let the loop run
    }
    producer_done.store(true, std::memory_order_release);
  });
  producer_thread.join();
  loop_thread.join();

  EXPECT_EQ(first_run, StopReason::kCycleLimit);
  EXPECT_EQ(rig.loop->cycles(), 10050u);
  EXPECT_EQ(checker.cycles, 10050);
  expectHandOverInvariants(rig, checker, producer.sent, loop_allocations, loop_deallocations);
}

// ---- The collision channel ----
// Scales cycle through "latch at once" (1e-6: any residual crosses), "off" (∞) and a self-checking value.
// The choice is a hash of seq, not seq % 3: the sequence numbers advance by 2 or 3 per producer round, which
// would lock seq % 3 onto one value.
double encodeScale(std::uint64_t seq) {
  switch (((seq * 2654435761u) >> 7) % 3) {
    case 0: return 1e-6;
    case 1: return std::numeric_limits<double>::infinity();
    default: return 1.0 + code(seq);
  }
}
double encodeRamp(std::uint64_t seq) { return 0.01 + code(seq); }

struct CollisionCheck {
  std::uint64_t scale_seq = 0, reset_seq = 0, trajectory_seq = 0;
  long torn = 0, backwards = 0, scale_changes = 0, reset_changes = 0;
  // Trajectories the loop took (appliedTrajectory), those the loop refused, and refusals without a reason.
  long trajectories = 0, refused = 0, refused_without_reason = 0;
  // Threaded run only: pacing as above, best effort (sanitizer builds slow the producer far more than the
  // loop): until cycle 5000 one producer round per 20 cycles, waiting at most 20 ms per cycle.
  const std::atomic<long>* producer_rounds = nullptr;
  static void hook(void* user, const ControlLoop& loop, std::uint64_t cycle) {
    auto* c = static_cast<CollisionCheck*>(user);
    if (c->producer_rounds != nullptr && cycle < 5000) {
      const std::int64_t give_up = monotonicNanos() + 20'000'000;
      while (c->producer_rounds->load(std::memory_order_relaxed) < static_cast<long>(cycle / 20) &&
             monotonicNanos() < give_up) {
        std::this_thread::yield();
      }
    }
    const ArmRuntime& arm = loop.arm(0);
    const ContactScaleCommand& k = arm.receivedContactScale();
    if (k.seq != 0) {
      c->torn += !(k.scale == encodeScale(k.seq));
      c->backwards += k.seq < c->scale_seq;
      c->scale_changes += k.seq != c->scale_seq;
      c->scale_seq = k.seq;
    }
    const CollisionResetCommand& r = arm.receivedCollisionReset();
    if (r.seq != 0) {
      c->torn += !(r.ramp_time == encodeRamp(r.seq));
      c->backwards += r.seq < c->reset_seq;
      c->reset_changes += r.seq != c->reset_seq;
      c->reset_seq = r.seq;
    }
    if (const TrajectoryBuffer* t = arm.appliedTrajectory()) {  // the only motion command of this test
      ++c->trajectories;
      c->backwards += t->id <= c->trajectory_seq;
      c->trajectory_seq = t->id;
      if (isRejection(arm.status().last_motion_status)) {
        ++c->refused;
        c->refused_without_reason += arm.lastRejection()[0] == '\0';
      }
    }
  }
};

// Frank's right arm with collision monitoring on (reaction stop) on the mock: its residual is what the
// mock's gravity-free unit joints differ from the model, so the latch follows the scale sent.
struct CollisionRig {
  ControllerSetup setup = loadControllerSetup(test::repoPath("config/frank.yaml"));
  CompliantController controller;
  ArmRuntime arm;
  MockHardware hw;
  ControlLoop loop;

  static ControllerOptions options(const ArmSetup& a) {
    ControllerOptions o = a.options;
    o.gravity_source = GravitySource::kNone;
    o.torque_sensor_sign = 1.0;
    o.collision.enabled = true;
    o.collision.reaction = CollisionReaction::kStop;
    return o;
  }
  static MockArmConfig mock(const ArmSetup& a) {
    MockArmConfig m;
    m.description = {"right", a.model.jointNames()};
    m.q0 = frankPosture();
    m.damping = Eigen::VectorXd::Constant(7, 0.5);
    return m;
  }
  CollisionRig()
      : controller(setup.arm("right").model, options(setup.arm("right")),
                   setup.arm("right").profile(setup.arm("right").initial_profile)),
        arm("right", controller, followerConfigFor(setup.arm("right").model, 16)),
        hw({mock(setup.arm("right"))}),
        loop(hw, {&arm}) {}
};

// The producer of the collision tests: a trajectory (refused in the loop whenever an event is latched), a
// contact scale, and a collision reset every other round — detection re-arms in the next cycle with the
// scale at ∞ (nothing crosses it), and a later 1e-6 latches again. It is also the feedback's consumer.
struct CollisionProducer {
  ArmRuntime& arm;
  JointTrajectory traj;
  std::uint64_t last_seq = 0;  // this thread is the arm's only sender: the next number is last_seq + 1
  std::uint64_t last_scale = 0, last_reset = 0;
  long rounds = 0, trajectories = 0, pool_full_without_reason = 0;
  ArmFeedback fb;

  explicit CollisionProducer(ArmRuntime& a) : arm(a), traj(test::onePointTrajectory(a, frankPosture(), 0.2)) {}

  void round() {
    std::uint64_t seq = 0;
    const Validation v = arm.sendTrajectory(traj, &seq);
    if (v.ok) {
      EXPECT_EQ(seq, last_seq + 1);
      last_seq = seq;
      ++trajectories;
    } else {
      pool_full_without_reason += v.reason.empty();
    }
    const Validation k = arm.sendContactScale(encodeScale(last_seq + 1), &seq);
    EXPECT_TRUE(k.ok) << k.reason;
    EXPECT_EQ(seq, last_seq + 1);
    last_scale = last_seq = seq;
    if (rounds % 2 == 0) {
      const Validation r = arm.sendCollisionReset(encodeRamp(last_seq + 1), &seq);
      EXPECT_TRUE(r.ok) << r.reason;
      EXPECT_EQ(seq, last_seq + 1);
      last_reset = last_seq = seq;
    }
    arm.pollFeedback(fb);
    ++rounds;
  }
};

// What holds however the two threads were scheduled; `fb` is the feedback after the loop ended.
void expectCollisionInvariants(const CollisionRig& rig, const CollisionCheck& checker, const CollisionProducer& p,
                               const ArmFeedback& fb, long loop_allocations, long loop_deallocations) {
  EXPECT_EQ(loop_allocations, 0) << "heap allocations in the loop thread";
  EXPECT_EQ(loop_deallocations, 0) << "heap deallocations in the loop thread";
  EXPECT_EQ(checker.torn, 0);
  EXPECT_EQ(checker.backwards, 0);
  EXPECT_EQ(checker.scale_seq, p.last_scale);
  EXPECT_EQ(checker.reset_seq, p.last_reset);
  EXPECT_EQ(fb.contact_scale_seq, p.last_scale);
  EXPECT_EQ(fb.collision_reset_seq, p.last_reset);
  EXPECT_EQ(fb.contact_scale, encodeScale(p.last_scale));
  // Every trajectory sent was taken by the loop (applied or refused there) or superseded by a newer one;
  // every refusal, in the loop or when sent, says why.
  EXPECT_EQ(checker.trajectories + static_cast<long>(fb.trajectories_superseded), p.trajectories);
  EXPECT_EQ(checker.refused_without_reason, 0);
  EXPECT_EQ(p.pool_full_without_reason, 0);
  EXPECT_TRUE(rig.controller.lastOutput().tau.allFinite());
  EXPECT_EQ(fb.external_torque.size(), 7);
  std::printf(
      "collision channel: %ld rounds, %ld trajectories sent, %ld scale changes seen, %llu events latched, %llu "
      "commands refused\n",
      p.rounds, p.trajectories, checker.scale_changes, static_cast<unsigned long long>(fb.collisions),
      static_cast<unsigned long long>(fb.commands_rejected));
}

// One thread, the loop stepped cycle by cycle: one producer round per cycle for 5000 cycles, then 1050
// without. The counts — changes seen, events latched, refusals — are the same on every run.
TEST(SteppedHandOver, CollisionChannelLatchesRefusesAndResetsEveryRun) {
  CollisionRig rig;
  CollisionCheck checker;
  rig.loop.setCycleHook(&CollisionCheck::hook, &checker);
  CollisionProducer producer(rig.arm);
  long loop_allocations = 0, loop_deallocations = 0;
  for (long k = 0; k < 6050; ++k) {
    if (k < 5000) producer.round();
    test::ScopedAllocationCount count;  // the cycle only, not the sends
    ASSERT_TRUE(rig.loop.cycle()) << "cycle " << k;
    loop_allocations += static_cast<long>(count.count());
    loop_deallocations += static_cast<long>(count.frees());
  }
  ArmFeedback fb;
  ASSERT_TRUE(rig.arm.pollFeedback(fb));
  expectCollisionInvariants(rig, checker, producer, fb, loop_allocations, loop_deallocations);
  EXPECT_GT(producer.rounds, 100) << "the producer hardly ran: the test proves little";
  EXPECT_GT(checker.scale_changes, 10);
  EXPECT_GT(fb.collisions, 10u) << "events hardly latched: the reaction, refusal and reset paths were not run";
  EXPECT_GT(fb.commands_rejected, 0u) << "no trajectory met a latched event: the refusal path was not run";
  // Stepped, every round's scale and reset are seen in the cycle after they were sent.
  EXPECT_EQ(producer.rounds, 5000);
  EXPECT_EQ(checker.scale_changes, 5000);
  EXPECT_EQ(checker.reset_changes, 2500);
  EXPECT_EQ(checker.refused, static_cast<long>(fb.commands_rejected));
}

// Two threads, free-running (with best-effort pacing): what ThreadSanitizer watches. How many scales the
// loop saw and how many events latched depend on the interleaving and are not asserted here (see above).
TEST(ThreadedHandOver, CollisionChannelWithoutAllocationTearingOrLoss) {
  CollisionRig rig;
  CollisionCheck checker;
  std::atomic<long> producer_rounds{0};
  checker.producer_rounds = &producer_rounds;
  rig.loop.setCycleHook(&CollisionCheck::hook, &checker);
  CollisionProducer producer(rig.arm);

  std::atomic<bool> producer_done{false};
  long loop_allocations = -1, loop_deallocations = -1;
  std::thread loop_thread([&] {
    test::ScopedAllocationCount count;
    rig.loop.run(6000);
    while (!producer_done.load(std::memory_order_acquire)) std::this_thread::yield();
    rig.loop.run(50);
    loop_allocations = static_cast<long>(count.count());
    loop_deallocations = static_cast<long>(count.frees());
  });
  std::thread producer_thread([&] {
    while (rig.loop.cycles() < 5000) {
      producer.round();
      producer_rounds.fetch_add(1, std::memory_order_relaxed);
      // At most one round per cycle (waiting 20 ms at most), so the loop tends to see the scales and resets
      // in turn: unpaced, TSan ran 3 rounds per cycle.
      const std::int64_t give_up = monotonicNanos() + 20'000'000;
      while (rig.loop.cycles() < static_cast<std::uint64_t>(producer.rounds) && monotonicNanos() < give_up)
        std::this_thread::yield();
    }
    producer_done.store(true, std::memory_order_release);
  });
  producer_thread.join();
  loop_thread.join();
  ArmFeedback fb;
  rig.arm.pollFeedback(fb);
  expectCollisionInvariants(rig, checker, producer, fb, loop_allocations, loop_deallocations);
}

}  // namespace
}  // namespace compliant
