// ArmRuntime's reference source: adopting a source change at the start of a cycle, and the hand-back to
// the follower (the stop to rest from the source's last output). Semantics in arm_runtime.hpp, "Reference
// source". Loop thread only: nothing here allocates.
#include <algorithm>

#include "compliant/runtime/arm_runtime.hpp"

namespace compliant {

bool ArmRuntime::sampleHandBack(double t) {
  const double tau = t - hand_back_t0_;
  for (Eigen::Index j = 0; j < desired_.q.size(); ++j) {
    const KnotState k = hand_back_[static_cast<std::size_t>(j)].evaluateHeld(tau);
    desired_.q[j] = k.p;
    desired_.dq[j] = k.v;
    desired_.ddq[j] = k.a;
  }
  return tau >= hand_back_[0].duration;  // one duration for every joint
}

void ArmRuntime::handBack(const JointState& state, double t) {
  source_ = nullptr;
  if (!desired_.q.allFinite() || !desired_.dq.allFinite() || !desired_.ddq.allFinite()) {
    holdWithFollower(state.q, t);  // the source's output was unusable: hold where the arm is
    return;
  }
  const bool moving = desired_.dq.cwiseAbs().maxCoeff() > 1e-9 || desired_.ddq.cwiseAbs().maxCoeff() > 1e-9;
  if (!moving) {
    holdWithFollower(desired_.q, t);
    return;
  }
  // One duration for every joint (the slowest joint's), so the stop stays on the source's path direction.
  const FollowerConfig& c = follower_.config();
  double T = c.stop_min_duration;
  for (Eigen::Index j = 0; j < desired_.q.size(); ++j) {
    const KnotState s0{desired_.q[j], desired_.dq[j], desired_.ddq[j]};
    T = std::max(T, stopDuration(s0, c.max_acceleration[j], c.stop_min_duration));
  }
  for (Eigen::Index j = 0; j < desired_.q.size(); ++j) {
    hand_back_[static_cast<std::size_t>(j)] = fitStopToRest({desired_.q[j], desired_.dq[j], desired_.ddq[j]}, T);
  }
  hand_back_t0_ = source_t_;  // desired_ is the source's output at source_t_: the stop continues from there
  handing_back_ = true;
}

void ArmRuntime::adoptSource(const JointState& state, double t) {
  if (!source_cmd_.fetch()) return;
  const ReferenceSourceCommand& c = source_cmd_.current();
  status_.reference_source_seq = c.seq;
  if (c.source == source_) return;
  if (collision_held_ && c.source != nullptr) return;  // not adopted: the collision reaction owns the arm
  if (c.source == nullptr) {
    handBack(state, t);
    return;
  }
  if (source_ == nullptr) {
    if (handing_back_) {  // take over from the hand-back stop where it is now
      sampleHandBack(t);
      handing_back_ = false;
    } else {
      follower_.sample(t, desired_);  // the follower's desired state now
    }
    follower_.stop(t);  // an active goal is preempted; the follower is not sampled while the source drives
  }
  source_ = c.source;
  source_->begin(t, state, desired_);
}

}  // namespace compliant
