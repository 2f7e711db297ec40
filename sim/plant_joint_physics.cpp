// The plant's joint physics (mujoco_plant.hpp): motor-side friction (smooth tanh or stick/slip with a bristle
// anchor), the elastic joints' rotors and springs integrated here, and what the link-side torque sensor sees
// over a period. MuJoCo integrates the links; the friction's slope goes through its implicit dof damping.
#include <algorithm>
#include <cmath>

#include "compliant/sim/mujoco_plant.hpp"

namespace compliant {

namespace {

// Sliding friction at velocity v with its slope ∂f/∂v: (F_c + (F_s − F_c)·exp(−(v/v_d)²))·tanh(v/v_s) + F_v·v.
// With F_s = F_c (breakaway_ratio 1) it is the plain tanh Coulomb + viscous model.
double kineticFriction(const PlantOptions& o, double Fc, double Fs, double Fv, double v, double& slope) {
  const double th = std::tanh(v / o.stribeck_velocity);
  const double vd2 = o.stribeck_decay_velocity * o.stribeck_decay_velocity;
  const double e = std::exp(-(v * v) / vd2);
  const double F = Fc + (Fs - Fc) * e;
  slope = F * (1.0 - th * th) / o.stribeck_velocity - (Fs - Fc) * e * 2.0 * v / vd2 * th + Fv;
  return F * th + Fv * v;
}

}  // namespace

// The smooth model of joint j at motor velocity v: Stribeck's kinetic curve without sticking; the slope, where
// the Stribeck fall makes it negative, is kept out of the implicit part (explicit, like the rest).
void MujocoPlant::smoothFriction(PlantArm& a, std::size_t j, double v) {
  const double load = options_.load_friction * a.tau_load[j];
  double slope = 0.0;
  const double f = kineticFriction(options_, a.coulomb[j] + load, a.breakaway[j] + load, a.viscous[j], v, slope);
  a.f_lin[j] = f;
  a.c_lin[j] = std::max(slope, 0.0);
}

// Stick/slip friction of joint j over one substep at motor velocity v (semi-implicit like the smooth model:
// the slope goes into dof_damping, the rest is applied explicitly; f_lin, c_lin keep both for the sensor).
//   stuck: a bristle anchored at θ_a holds the joint, f = k_b(θ − θ_a) + c_b·v, until |k_b(θ − θ_a)| > F_s;
//   slipping: f = (F_c + (F_s − F_c)·exp(−(v/v_d)²))·tanh(v/v_s) + F_v·v; once it has moved faster than
//   2·v_stick, a joint slower than v_stick sticks again, the anchor placed so that the force is continuous.
// F_c and F_s grow by load_friction·|τ_link| (the transmitted torque of the last period).
void MujocoPlant::frictionStep(PlantArm& a, std::size_t j, double theta, double v) {
  const PlantOptions& o = options_;
  const double load = o.load_friction * a.tau_load[j];
  const double Fc = a.coulomb[j] + load, Fs = a.breakaway[j] + load, Fv = a.viscous[j];
  if (!(Fs > 0.0)) a.stuck[j] = 0;  // no dry friction at all: nothing to stick with
  const double k = Fs > 0.0 ? Fs / o.presliding : 0.0, c = a.bristle_c[j];
  const auto kinetic = [&](double vel, double& slope) { return kineticFriction(o, Fc, Fs, Fv, vel, slope); };
  if (!a.stuck[j]) {
    if (std::abs(v) > 2.0 * o.stick_velocity) a.armed[j] = 1;
    if (a.armed[j] && std::abs(v) < o.stick_velocity && Fs > 0.0) {
      double slope = 0.0;
      const double spring = std::clamp(kinetic(v, slope) - c * v, -Fs, Fs);
      a.anchor[j] = theta - spring / k;
      a.stuck[j] = 1;
    }
  }
  if (a.stuck[j]) {
    const double spring = k * (theta - a.anchor[j]);
    if (std::abs(spring) <= Fs) {
      a.f_lin[j] = spring + c * v;
      a.c_lin[j] = c;
      return;
    }
    a.stuck[j] = 0;  // breakaway
    a.armed[j] = 0;
  }
  double slope = 0.0;
  const double f = kinetic(v, slope);
  const double ci = std::max(slope, 0.0);
  a.f_lin[j] = f;
  a.c_lin[j] = ci;
}

void MujocoPlant::elasticSubstep(PlantArm& a) {
  const double h = model_->opt.timestep;
  for (std::size_t j = 0; j < a.dof_adr.size(); ++j) {
    const int d = a.dof_adr[j];
    const double q = data_->qpos[a.qpos_adr[j]], qd = data_->qvel[d];
    const double th = a.rotor_q[j], v = a.rotor_dq[j];
    const double B = a.armature[j], K = a.stiffness[j], D = a.spring_damping[j];
    if (options_.stiction) {
      frictionStep(a, j, th, v);
    } else {
      smoothFriction(a, j, v);
    }
    const double c = a.c_lin[j];
    // Rotor: spring explicit (its mode, ≤ 30 Hz, is resolved), the friction's slope implicit.
    const double v_new = (B / h * v + a.u[j] - (a.f_lin[j] - c * v) - K * (th - q) - D * (v - qd)) / (B / h + c);
    a.tau_f[j] = a.f_lin[j] + c * (v_new - v);
    a.rotor_dq[j] = v_new;
    a.rotor_q[j] = th + h * v_new;
    // Link: K(θ⁺ − q) + D·θ̇⁺ explicit, −(D + h·K)·q̇⁺ through MuJoCo's implicit dof damping.
    model_->dof_damping[d] = D + h * K;
    data_->qfrc_applied[d] = K * (a.rotor_q[j] - q) + D * v_new;
  }
}

void MujocoPlant::substep() {
  for (auto& a : arms_) {
    if (elastic_) {
      elasticSubstep(a);
      continue;
    }
    for (std::size_t j = 0; j < a.motor_dof_adr.size(); ++j) {
      const int d = a.motor_dof_adr[j];
      const double v = data_->qvel[d];
      if (options_.stiction) {
        const int mq = a.rotor_qpos_adr.empty() ? a.qpos_adr[j] : a.rotor_qpos_adr[j];
        frictionStep(a, j, data_->qpos[mq], v);
        model_->dof_damping[d] = a.c_lin[j];
        data_->qfrc_applied[d] = -(a.f_lin[j] - a.c_lin[j] * v);
        continue;
      }
      smoothFriction(a, j, v);
      // Implicit part −c·v⁺ through MuJoCo's (implicit) dof damping, the rest explicitly.
      model_->dof_damping[d] = a.c_lin[j];
      data_->qfrc_applied[d] = -(a.f_lin[j] - a.c_lin[j] * v);
    }
  }
  const double step_start = data_->time;  // MuJoCo's own reset after a bad qacc sets it back to 0
  mj_step(model_, data_);
  checkDivergence(step_start);
}

// `steps` substeps of length h [s]; per substep the friction applied and, on a rigid plant, the link torque
// averaged over the period; at its end the springs' torque (flexible, elastic).
void MujocoPlant::integratePeriod(int steps, double h) {
  for (int s = 0; s < steps; ++s) {
    for (auto& a : arms_) {
      for (std::size_t j = 0; j < a.motor_dof_adr.size(); ++j) a.dq_prev[j] = data_->qvel[a.motor_dof_adr[j]];
    }
    substep();
    for (auto& a : arms_) {
      if (elastic_) continue;  // tau_f set by the rotor integration, the sensor is the spring (below)
      for (std::size_t j = 0; j < a.motor_dof_adr.size(); ++j) {
        const double qdd = (data_->qvel[a.motor_dof_adr[j]] - a.dq_prev[j]) / h;
        a.tau_f[j] = a.f_lin[j] + a.c_lin[j] * h * qdd;  // the friction the step applied
        // Rigid: average over the period, a torque sensor with a bandwidth of the control rate.
        if (a.rotor_qpos_adr.empty()) a.tau_link[j] += (a.u[j] - a.tau_f[j] - a.armature[j] * qdd) / steps;
      }
    }
  }
  for (auto& a : arms_) {
    // Flexible: the spring's torque at the end of the period, when read() samples q and q̇.
    for (std::size_t j = 0; j < a.rotor_qpos_adr.size(); ++j) {
      const double defl = data_->qpos[a.rotor_qpos_adr[j]] - data_->qpos[a.qpos_adr[j]];
      const double rate = data_->qvel[a.motor_dof_adr[j]] - data_->qvel[a.dof_adr[j]];
      a.tau_link[j] = a.stiffness[j] * defl + a.spring_damping[j] * rate;
    }
    if (!elastic_) continue;
    for (std::size_t j = 0; j < a.dof_adr.size(); ++j) {
      const double defl = a.rotor_q[j] - data_->qpos[a.qpos_adr[j]];
      const double rate = a.rotor_dq[j] - data_->qvel[a.dof_adr[j]];
      a.tau_link[j] = a.stiffness[j] * defl + a.spring_damping[j] * rate;
    }
  }
}

// At rest every joint is stuck with its bristle relaxed; the bristle's damper is critical for the joint's
// inertia at this configuration (M_jj + B, from MuJoCo's mass matrix; rotor only when flexible), so a load step
// does not overshoot through the breakaway.
void MujocoPlant::resetFriction() {
  for (auto& a : arms_) {
    for (std::size_t j = 0; j < a.joint_id.size(); ++j) {
      const int mq = a.rotor_qpos_adr.empty() ? a.qpos_adr[j] : a.rotor_qpos_adr[j];
      a.anchor[j] = elastic_ ? a.rotor_q[j] : data_->qpos[mq];
      a.stuck[j] = 1;
      a.armed[j] = 0;
    }
  }
  for (auto& a : arms_) {
    for (std::size_t j = 0; j < a.joint_id.size(); ++j) {
      const int d = a.motor_dof_adr[j];
      const double inertia = elastic_ ? a.armature[j] : data_->qM[model_->dof_Madr[d]];
      a.bristle_c[j] = 2.0 * std::sqrt(a.bristle_k[j] * inertia);
    }
  }
}

}  // namespace compliant
