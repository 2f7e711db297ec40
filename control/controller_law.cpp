// The paper's law, τ_q + τ_x (+ τ_ff), at the feedback state q_fb with the gains in force: the equations at
// the top of compliant_controller.hpp, one function per term. The cycle (controller_cycle.cpp) adds τ̂f and g.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "compliant/control/compliant_controller.hpp"
#include "compliant/core/angles.hpp"

namespace compliant {

void CompliantController::law(const JointState& state, const JointTarget& target, Cycle& c) {
  const GainSet& gains = schedule_.active();
  evaluateKinematics(state, target, c);  // also decides whether the task term runs
  const GainSet& damped = designDamping(gains, c);
  jointImpedance(damped, target, c);  // τ_q
  projectIntoNullSpace();             // τ_q off the tip
  taskImpedance(damped, target, c);   // τ_x
  // After resetCollision(): the reaction fading out while the gains ramp up (CollisionMonitor).
  if (collision_ && collision_->resuming())
    out_.tau_joint += collision_->weight() * collision_->reactionTorque(feedbackPosition(), feedbackVelocity());
  feedforward(gains, target);  // τ_ff
  // The energy tank refills with what the damping dissipated over this period, less what the stiffening drew.
  if (tank_.limiting()) tank_.refill(c.damping_power * c.dt);
}

void CompliantController::evaluateKinematics(const JointState& state, const JointTarget& target, Cycle& c) {
  // The task term runs also while ramping towards task gains: the stiffening bound needs the task error
  // before the gains act.
  const GainSet& gains = schedule_.active();
  c.task_active = (gains.task_stiffness.array() != 0.0).any() || (gains.task_damping.array() != 0.0).any() ||
                  (schedule_.target().task_stiffness.array() != 0.0).any();
  c.desired_jacobian = c.task_active && options_.velocity_feedforward &&
                       options_.desired_tip_velocity == DesiredTipVelocity::kDesiredJacobian;
  using Gravity = CyclePlan::Gravity;
  const bool feedback_pass = c.task_active || options_.null_space_projection || options_.limits.anyTool();
  const bool gravity_on_feedback = feedback_pass && plan_.gravity == Gravity::kFeedbackPass;
  const bool gravity_on_desired = c.task_active && plan_.gravity == Gravity::kDesiredPass;
  if (feedback_pass) {
    // The task term looks at the link: with a motor-angle estimate, the link angle it implies.
    const Eigen::VectorXd& q_fb = feedbackPosition();
    if (plan_.task_at_link_angle) link_fb_ = q_fb - tau_link_.cwiseQuotient(joint_stiffness_);
    kin_fb_.compute(
        plan_.task_at_link_angle ? link_fb_ : q_fb,
        KinematicsData::kPose | KinematicsData::kJacobian | (gravity_on_feedback ? KinematicsData::kGravity : 0u));
  }
  if (c.task_active) {
    kin_des_.compute(target.q, (c.desired_jacobian ? KinematicsData::kJacobian : 0u) |
                                   (gravity_on_desired ? KinematicsData::kGravity : 0u));
  }
  if (plan_.gravity == Gravity::kNone) {
    out_.gravity.setZero();
  } else if (gravity_on_feedback) {
    out_.gravity = kin_fb_.gravityTorque();
  } else if (gravity_on_desired) {
    out_.gravity = kin_des_.gravityTorque();
  } else {
    const bool at_desired = plan_.gravity == Gravity::kDesiredPass;
    if (at_desired || !c.gravity_at_q_ready)
      kin_gravity_.compute(at_desired ? target.q : state.q, KinematicsData::kGravity);
    out_.gravity = kin_gravity_.gravityTorque();
  }
}

const GainSet& CompliantController::designDamping(const GainSet& gains, const Cycle& c) {
  // The damping from ratios and the inertia at q_fb (options.damping_design), else the gains' own.
  if (!damping_design_) return gains;
  damping_design_->apply(gains, feedbackPosition(), kin_fb_.jacobian(), c.task_active, c.dt, designed_gains_);
  return designed_gains_;
}

void CompliantController::jointImpedance(const GainSet& gains, const JointTarget& target, Cycle& c) {
  const Eigen::VectorXd& q_fb = feedbackPosition();
  const Eigen::VectorXd& dq_fb = feedbackVelocity();
  for (Eigen::Index i = 0; i < q_fb.size(); ++i) {
    double e = q_fb[i] - target.q[i];
    if (model_->isContinuous(static_cast<std::size_t>(i))) e = wrapToPi(e);
    if (options_.flexible_joint_offset) e -= out_.gravity[i] / joint_stiffness_[i];
    const double dq_des = options_.velocity_feedforward ? target.dq[i] : 0.0;
    const double bound = options_.max_joint_damping_torque[i];
    const double d =
        std::max(gains.joint_damping[i],
                 options_.min_damping_ratio * 2.0 * std::sqrt(gains.joint_stiffness[i] * options_.rotor_inertia[i]));
    const double damping = std::clamp(d * (dq_fb[i] - dq_des), -bound, bound);
    out_.tau_joint[i] = -gains.joint_stiffness[i] * e - damping;
    c.damping_power += damping * (dq_fb[i] - dq_des);
    joint_error_[i] = e;
  }
}

void CompliantController::projectIntoNullSpace() {
  if (!options_.null_space_projection) return;
  // τ_q ← (I − Jᵀ (J Jᵀ + λ²I)⁻¹ J) τ_q: the joint term no longer pushes the tip.
  const Jacobian& J = kin_fb_.jacobian();
  const double lambda = options_.null_space_regularization;
  Matrix6d JJt = J.lazyProduct(J.transpose());
  JJt.diagonal().array() += lambda * lambda;
  const Vector6d y = JJt.ldlt().solve(J.lazyProduct(out_.tau_joint).eval());
  out_.tau_joint.noalias() -= J.transpose().lazyProduct(y);
}

void CompliantController::taskImpedance(const GainSet& gains, const JointTarget& target, Cycle& c) {
  if (!c.task_active) {
    out_.tau_task.setZero();
    task_error_.setZero();
    return;
  }
  const Jacobian& J = kin_fb_.jacobian();
  const Vector6d e = poseError(kin_fb_.tipPose(), kin_des_.tipPose(), options_.orientation_error);
  // J q̇_fb − ẋ*, with ẋ* = J(q*) q̇* or (desired_tip_velocity = feedback_jacobian, the paper's code) J q̇*.
  Vector6d velocity_error = J.lazyProduct(feedbackVelocity());
  if (c.desired_jacobian) {
    velocity_error -= kin_des_.jacobian().lazyProduct(target.dq);
  } else if (options_.velocity_feedforward) {
    velocity_error -= J.lazyProduct(target.dq);
  }
  const Vector6d damping = (gains.task_damping * velocity_error)
                               .cwiseMin(options_.max_task_damping_wrench)
                               .cwiseMax(-options_.max_task_damping_wrench);
  Vector6d wrench = -gains.task_stiffness * e;
  out_.task_force_limited =
      saturateSpringWrench(wrench, options_.limits.task_force_limit, options_.limits.task_torque_limit);
  wrench -= damping;
  c.damping_power += damping.dot(velocity_error);
  task_error_ = e;
  out_.tau_task.noalias() = J.transpose().lazyProduct(wrench);
}

void CompliantController::feedforward(const GainSet& gains, const JointTarget& target) {
  if (!(gains.feedforward_scale > 0.0)) {
    out_.tau_feedforward.setZero();
    return;
  }
  dynamics_desired_.compute(target.q, target.dq, DynamicsData::kMass | DynamicsData::kCoriolis);
  out_.tau_feedforward.noalias() = dynamics_desired_.massMatrix() * target.ddq;
  out_.tau_feedforward += options_.rotor_inertia.cwiseProduct(target.ddq) + dynamics_desired_.coriolisTorque();
  out_.tau_feedforward *= gains.feedforward_scale;
}

}  // namespace compliant
