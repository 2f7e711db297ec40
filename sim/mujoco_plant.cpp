#include "compliant/sim/mujoco_plant.hpp"

#include "plant_model_edits.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace compliant {

namespace {

Eigen::VectorXd perJoint(const Eigen::VectorXd& given, const Eigen::VectorXd& fallback, std::size_t n,
                         const char* what) {
  const Eigen::VectorXd& v = given.size() ? given : fallback;
  if (static_cast<std::size_t>(v.size()) != n) {
    throw SimError(std::string("plant.") + what + ": expected " + std::to_string(n) + " values, got " +
                   std::to_string(v.size()));
  }
  return v;
}

// The actuator driving joint `jid` (throws if none or more than one).
int actuatorOf(const mjModel* m, int jid, const std::string& name) {
  int act = -1;
  for (int k = 0; k < m->nu; ++k) {
    if (m->actuator_trntype[k] == mjTRN_JOINT && m->actuator_trnid[2 * k] == jid) {
      if (act >= 0) throw SimError("MJCF joint '" + name + "' has more than one actuator");
      act = k;
    }
  }
  return act;
}

// The fixed tendon `<joint>_spring` = coef_r·θ + coef_l·q with coef_r = 1, coef_l = −1 (throws otherwise).
int springTendon(const mjModel* m, const std::string& joint, int rotor, int link) {
  const std::string name = joint + "_spring";
  const int t = mj_name2id(m, mjOBJ_TENDON, name.c_str());
  if (t < 0)
    throw SimError("flexible MJCF: no tendon '" + name + "' coupling '" + joint + "_rotor' to '" + joint + "'");
  const int adr = m->tendon_adr[t];
  bool ok = m->tendon_num[t] == 2;
  for (int w = adr; ok && w < adr + 2; ++w) {
    ok = m->wrap_type[w] == mjWRAP_JOINT &&
         ((m->wrap_objid[w] == rotor && m->wrap_prm[w] == 1.0) || (m->wrap_objid[w] == link && m->wrap_prm[w] == -1.0));
  }
  if (!ok) {
    throw SimError("flexible MJCF: tendon '" + name + "': expected a fixed tendon (" + joint + "_rotor, coef 1) + (" +
                   joint + ", coef -1)");
  }
  return t;
}

}  // namespace

MujocoPlant::MujocoPlant(const PlantOptions& options, std::vector<ArmDescription> arms)
    : options_(options), descriptions_(std::move(arms)), rng_(options.seed), loop_rng_(options.seed ^ 0x9e3779b9u) {
  char error[1000] = "";
  const std::string path = plantModelPath(options_);
  model_ = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!model_) throw SimError("cannot load MJCF '" + path + "': " + error);
  try {
    configure();
  } catch (...) {  // the destructor does not run for a constructor that throws
    if (data_) mj_deleteData(data_);
    mj_deleteModel(model_);
    data_ = nullptr;
    model_ = nullptr;
    throw;
  }
}

void MujocoPlant::configure() {
  const std::string path = plantModelPath(options_);
  validate(options_);  // every bound is plantOptionTable()'s (sim/plant_options.cpp)
  substeps_ = options_.substeps > 0
                  ? options_.substeps
                  : std::max(1, static_cast<int>(std::lround(options_.control_period / model_->opt.timestep)));
  model_->opt.timestep = options_.control_period / substeps_;
  model_->opt.integrator = options_.implicit_integrator ? mjINT_IMPLICIT : mjINT_EULER;
  nominal_timestep_ = model_->opt.timestep;
  elastic_ = options_.elastic_joints;

  for (const auto& desc : descriptions_) {
    PlantArm a;
    a.description = desc;
    const std::size_t n = desc.joint_names.size();
    a.coulomb = options_.friction_scale * perJoint(options_.coulomb, gen3DefaultCoulomb(), n, "coulomb");
    a.viscous = options_.friction_scale * perJoint(options_.viscous, gen3DefaultViscous(), n, "viscous");
    for (std::size_t j = 0; j < n; ++j) {
      const std::string& name = desc.joint_names[j];
      const int jid = mj_name2id(model_, mjOBJ_JOINT, name.c_str());
      if (jid < 0) throw SimError("MJCF has no joint '" + name + "' (arm '" + desc.name + "')");
      if (model_->jnt_type[jid] != mjJNT_HINGE) throw SimError("MJCF joint '" + name + "' is not a hinge");
      a.joint_id.push_back(jid);
      a.qpos_adr.push_back(model_->jnt_qposadr[jid]);
      a.dof_adr.push_back(model_->jnt_dofadr[jid]);
      const std::string rotor_name = name + "_rotor";
      const int rid = mj_name2id(model_, mjOBJ_JOINT, rotor_name.c_str());
      if (rid >= 0) {
        // Flexible joint: the motor drives the rotor hinge; a spring tendon couples it to the link.
        if (model_->jnt_type[rid] != mjJNT_HINGE) throw SimError("MJCF joint '" + rotor_name + "' is not a hinge");
        if (actuatorOf(model_, jid, name) >= 0) {
          throw SimError("flexible MJCF: link joint '" + name + "' must not have an actuator (its rotor has)");
        }
        const int act = actuatorOf(model_, rid, rotor_name);
        if (act < 0) throw SimError("MJCF joint '" + rotor_name + "' has no actuator");
        a.actuator_id.push_back(act);
        a.rotor_joint_id.push_back(rid);
        a.rotor_qpos_adr.push_back(model_->jnt_qposadr[rid]);
        a.motor_dof_adr.push_back(model_->jnt_dofadr[rid]);
        a.tendon_id.push_back(springTendon(model_, name, rid, jid));
      } else {
        const int act = actuatorOf(model_, jid, name);
        if (act < 0) throw SimError("MJCF joint '" + name + "' has no actuator");
        a.actuator_id.push_back(act);
        a.motor_dof_adr.push_back(model_->jnt_dofadr[jid]);
      }
    }
    const bool flexible = !a.rotor_joint_id.empty();
    if (flexible && a.rotor_joint_id.size() != n) {
      throw SimError("MJCF: arm '" + desc.name + "' mixes rigid and flexible joints");
    }
    if (!arms_.empty() && flexible != flexible_) throw SimError("MJCF: some arms are flexible, some rigid");
    flexible_ = flexible;
    if (options_.flexible_joints && !flexible) {
      throw SimError("plant.flexible_joints: '" + path + "' has no rotor hinges ('" + desc.joint_names[0] +
                     "_rotor') for arm '" + desc.name + "'");
    }
    if (options_.rotor_inertia.size()) {
      const Eigen::VectorXd B = perJoint(options_.rotor_inertia, options_.rotor_inertia, n, "rotor_inertia");
      for (std::size_t j = 0; j < n; ++j) model_->dof_armature[a.motor_dof_adr[j]] = B[j];
    }
    a.armature.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      const int d = a.motor_dof_adr[j];
      a.armature[j] = model_->dof_armature[d];
      // The simulator owns joint friction: anything the MJCF adds would be friction the sensor model misses.
      // (dof_damping of the motor dofs is rewritten every substep: the implicit part of the friction.)
      for (int dd : {d, a.dof_adr[j]}) {
        model_->dof_frictionloss[dd] = 0.0;
        model_->dof_damping[dd] = 0.0;
      }
    }
    if (elastic_) {
      if (flexible) throw SimError("plant.elastic_joints: '" + path + "' already has rotor hinges (use a rigid MJCF)");
      a.stiffness = perJoint(options_.joint_stiffness, gen3DefaultJointStiffness(), n, "joint_stiffness");
      a.spring_damping = perJoint(options_.joint_spring_damping, gen3DefaultSpringDamping(), n, "joint_spring_damping");
      for (std::size_t j = 0; j < n; ++j) {
        if (!(a.stiffness[j] > 0.0)) throw SimError("plant.joint_stiffness: expected > 0");
        if (!(a.spring_damping[j] >= 0.0)) throw SimError("plant.joint_spring_damping: expected >= 0");
        model_->dof_armature[a.dof_adr[j]] = 0.0;  // B moves to the rotor this class integrates
      }
    }
    if (flexible) {
      if (options_.joint_stiffness.size()) {
        const Eigen::VectorXd K = perJoint(options_.joint_stiffness, options_.joint_stiffness, n, "joint_stiffness");
        for (std::size_t j = 0; j < n; ++j) {
          if (!(K[j] > 0.0)) throw SimError("plant.joint_stiffness: expected > 0");
          model_->tendon_stiffness[a.tendon_id[j]] = K[j];
        }
      }
      if (options_.joint_spring_damping.size()) {
        const Eigen::VectorXd D =
            perJoint(options_.joint_spring_damping, options_.joint_spring_damping, n, "joint_spring_damping");
        for (std::size_t j = 0; j < n; ++j) {
          if (!(D[j] >= 0.0)) throw SimError("plant.joint_spring_damping: expected >= 0");
          model_->tendon_damping[a.tendon_id[j]] = D[j];
        }
      }
      a.stiffness.resize(n);
      a.spring_damping.resize(n);
      for (std::size_t j = 0; j < n; ++j) {
        const int t = a.tendon_id[j];
        if (!(model_->tendon_stiffness[t] > 0.0)) {
          throw SimError("flexible MJCF: tendon of '" + desc.joint_names[j] + "' has no stiffness");
        }
        model_->tendon_lengthspring[t] = 0.0;  // spring at rest when θ = q
        a.stiffness[j] = model_->tendon_stiffness[t];
        a.spring_damping[j] = model_->tendon_damping[t];
      }
    }
    a.u = a.tau_f = a.tau_link = a.dq_prev = a.f_lin = a.c_lin = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    a.u_cmd = a.u_next = a.torque_offset = a.torque_drift = a.anchor = a.q_enc = a.dq_filt = a.tau_load = a.u;
    if (elastic_) a.rotor_q = a.rotor_dq = a.u;
    a.breakaway = options_.breakaway_ratio * a.coulomb;
    a.bristle_k = a.bristle_c = a.u;
    a.stuck.assign(n, 1);
    a.armed.assign(n, 0);
    arms_.push_back(std::move(a));
  }
  perturbModel();
  for (const auto& p : options_.payloads) {
    if (p.body.empty()) continue;
    if (!(p.mass > 0.0)) throw SimError("plant.payload.mass: expected > 0 for body '" + p.body + "'");
    addPointMass(model_, bodyId(p.body), p.mass, p.com);
  }
  body_pos0_.assign(model_->body_pos, model_->body_pos + 3 * model_->nbody);
  data_ = mj_makeData(model_);
  reset("", {});
}

MujocoPlant::~MujocoPlant() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

int MujocoPlant::bodyId(const std::string& name) const {
  const int id = mj_name2id(model_, mjOBJ_BODY, name.c_str());
  if (id < 0) throw SimError("MJCF has no body '" + name + "'");
  return id;
}

int MujocoPlant::siteId(const std::string& name) const {
  const int id = mj_name2id(model_, mjOBJ_SITE, name.c_str());
  if (id < 0) throw SimError("MJCF has no site '" + name + "'");
  return id;
}

void MujocoPlant::reset(const std::string& key, const std::vector<Eigen::VectorXd>& q) {
  const int k = key.empty() ? -1 : mj_name2id(model_, mjOBJ_KEY, key.c_str());
  if (!key.empty() && k < 0) throw SimError("MJCF has no keyframe '" + key + "'");
  if (k >= 0) {
    mj_resetDataKeyframe(model_, data_, k);
  } else {
    mj_resetData(model_, data_);
  }
  for (std::size_t i = 0; i < arms_.size() && i < q.size(); ++i) {
    if (q[i].size() == 0) continue;
    if (static_cast<std::size_t>(q[i].size()) != arms_[i].qpos_adr.size()) {
      throw SimError("initial configuration of arm '" + arms_[i].description.name + "': expected " +
                     std::to_string(arms_[i].qpos_adr.size()) + " values, got " + std::to_string(q[i].size()));
    }
    for (std::size_t j = 0; j < arms_[i].qpos_adr.size(); ++j) data_->qpos[arms_[i].qpos_adr[j]] = q[i][j];
  }
  for (auto& a : arms_) {  // rotors at the links' angles, so the rotor's qpos0 of the MJCF does not leak in
    for (std::size_t j = 0; j < a.rotor_qpos_adr.size(); ++j)
      data_->qpos[a.rotor_qpos_adr[j]] = data_->qpos[a.qpos_adr[j]];
  }
  mj_forward(model_, data_);
  for (auto& a : arms_) {
    a.u.setZero();
    a.tau_f.setZero();
    // At rest the sensor carries the gravity load: τ_link = qfrc_bias (u = 0 would let the arm fall, and
    // the first controller cycle reads this). Flexible: each spring is pre-loaded to carry it, θ = q + g/K_s.
    for (std::size_t j = 0; j < a.dof_adr.size(); ++j) {
      a.tau_link[j] = data_->qfrc_bias[a.dof_adr[j]];
      if (!a.rotor_qpos_adr.empty()) data_->qpos[a.rotor_qpos_adr[j]] += a.tau_link[j] / a.stiffness[j];
    }
  }
  if (flexible_) mj_forward(model_, data_);
  for (auto& a : arms_) {
    if (!elastic_) continue;
    for (std::size_t j = 0; j < a.dof_adr.size(); ++j) {  // each spring carries gravity: θ = q + g/K_s
      a.rotor_q[j] = data_->qpos[a.qpos_adr[j]] + a.tau_link[j] / a.stiffness[j];
      a.rotor_dq[j] = 0.0;
    }
    for (int act : a.actuator_id) data_->ctrl[act] = 0.0;  // the motor drives the rotor, never the link
  }
  for (auto& a : arms_) {
    // The actuator was holding the arm before the first command: with latency, the first period gets g(q).
    a.u_cmd = options_.latency_cycles > 0 ? a.tau_link : a.u;
    a.u_next = a.u_cmd;
    a.tau_load = a.tau_link.cwiseAbs();
    for (std::size_t j = 0; j < a.joint_id.size(); ++j) {
      const int mq = a.rotor_qpos_adr.empty() ? a.qpos_adr[j] : a.rotor_qpos_adr[j];
      a.anchor[j] = elastic_ ? a.rotor_q[j] : data_->qpos[mq];  // at rest, stuck, bristle relaxed
      a.stuck[j] = 1;
      a.armed[j] = 0;
    }
  }
  // The bristle's damper: critical for the joint's inertia at this configuration (M_jj + B, from MuJoCo's
  // mass matrix; rotor only when flexible), so a load step does not overshoot through the breakaway.
  for (auto& a : arms_) {
    for (std::size_t j = 0; j < a.joint_id.size(); ++j) {
      const int d = a.motor_dof_adr[j];
      const double inertia = elastic_ ? a.armature[j] : data_->qM[model_->dof_Madr[d]];
      a.bristle_c[j] = 2.0 * std::sqrt(a.bristle_k[j] * inertia);
    }
  }
  model_->opt.timestep = nominal_timestep_;
  last_period_ = 0.0;
  lost_cycles_ = 0;
  sensors_sampled_ = false;
  sampleSensors();
  rng_.seed(options_.seed);
  noise_.reset();
  loop_rng_.seed(options_.seed ^ 0x9e3779b9u);
  unit_.reset();
}

void MujocoPlant::sampleSensors() {
  const double res = options_.encoder_resolution;
  const double fc = options_.velocity_filter_hz;
  const bool have_period = sensors_sampled_ && last_period_ > 0.0;
  const double alpha = have_period ? 1.0 - std::exp(-2.0 * M_PI * fc * last_period_) : 0.0;
  for (auto& a : arms_) {
    for (std::size_t j = 0; j < a.qpos_adr.size(); ++j) {
      const double q = data_->qpos[a.qpos_adr[j]];
      const double qe = res > 0.0 ? res * std::round(q / res) : q;
      if (fc > 0.0) {
        if (have_period) {
          const double raw = (qe - a.q_enc[j]) / last_period_;
          a.dq_filt[j] += alpha * (raw - a.dq_filt[j]);
        } else {
          a.dq_filt[j] = data_->qvel[a.dof_adr[j]];
        }
      }
      a.q_enc[j] = qe;
    }
  }
  sensors_sampled_ = true;
}

void MujocoPlant::offsetBody(int b, const Eigen::Vector3d& offset) {
  if (b < 0 || b >= model_->nbody) return;
  for (int k = 0; k < 3; ++k) model_->body_pos[3 * b + k] = body_pos0_[3 * b + k] + offset[k];
  mj_forward(model_, data_);
}

bool MujocoPlant::read(std::vector<JointState>& states) {
  if (states.size() != arms_.size()) return false;
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    const PlantArm& a = arms_[i];
    JointState& s = states[i];
    const std::size_t n = a.qpos_adr.size();
    if (static_cast<std::size_t>(s.q.size()) != n || static_cast<std::size_t>(s.dq.size()) != n ||
        static_cast<std::size_t>(s.tau_J.size()) != n) {
      return false;
    }
    const bool encoder = options_.encoder_resolution > 0.0;
    const bool filtered = options_.velocity_filter_hz > 0.0;
    const bool biased = options_.torque_offset_std > 0.0 || options_.torque_drift_std > 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      s.q[j] = encoder ? a.q_enc[j] : data_->qpos[a.qpos_adr[j]];
      s.dq[j] = filtered ? a.dq_filt[j] : data_->qvel[a.dof_adr[j]];
      double noise = 0.0;
      if (options_.torque_noise_std > 0.0) noise = options_.torque_noise_std * noise_(rng_);
      s.tau_J[j] = options_.torque_sign * a.tau_link[j] + noise;
      if (biased) s.tau_J[j] += a.torque_offset[j] + a.torque_drift[j] * data_->time;
    }
  }
  return true;
}

bool MujocoPlant::write(const std::vector<Eigen::VectorXd>& torques) {
  if (torques.size() != arms_.size()) return false;
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    if (torques[i].size() != arms_[i].u.size() || !torques[i].allFinite()) return false;
  }
  // A lost cycle: the command never reaches the actuators, which hold the last one that did.
  if (options_.lost_cycle_rate > 0.0 && unit_(loop_rng_) < options_.lost_cycle_rate) {
    ++lost_cycles_;
    return true;
  }
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    PlantArm& a = arms_[i];
    a.u_cmd = torques[i];
    if (options_.latency_cycles > 0) continue;  // advance() applies it a period later
    a.u = a.u_cmd;
    if (elastic_) continue;  // the rotor integration applies u
    for (std::size_t j = 0; j < a.actuator_id.size(); ++j) data_->ctrl[a.actuator_id[j]] = a.u[j];
  }
  return true;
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
  const auto kinetic = [&](double vel, double& slope) {
    const double th = std::tanh(vel / o.stribeck_velocity);
    const double e = std::exp(-(vel * vel) / (o.stribeck_decay_velocity * o.stribeck_decay_velocity));
    const double F = Fc + (Fs - Fc) * e;
    slope = F * (1.0 - th * th) / o.stribeck_velocity -
            (Fs - Fc) * e * 2.0 * vel / (o.stribeck_decay_velocity * o.stribeck_decay_velocity) * th + Fv;
    return F * th + Fv * vel;
  };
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
  const double h = model_->opt.timestep, vs = options_.stribeck_velocity;
  for (std::size_t j = 0; j < a.dof_adr.size(); ++j) {
    const int d = a.dof_adr[j];
    const double q = data_->qpos[a.qpos_adr[j]], qd = data_->qvel[d];
    const double th = a.rotor_q[j], v = a.rotor_dq[j];
    const double B = a.armature[j], K = a.stiffness[j], D = a.spring_damping[j];
    if (options_.stiction) {
      frictionStep(a, j, th, v);
    } else {
      const double Fc = a.coulomb[j] + options_.load_friction * a.tau_load[j];
      const double t = std::tanh(v / vs);
      a.f_lin[j] = Fc * t + a.viscous[j] * v;
      a.c_lin[j] = Fc * (1.0 - t * t) / vs + a.viscous[j];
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
  const double vs = options_.stribeck_velocity;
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
      // Coulomb, plus its load-dependent part (none on the ideal plant: load_friction = 0).
      const double Fc =
          options_.load_friction > 0.0 ? a.coulomb[j] + options_.load_friction * a.tau_load[j] : a.coulomb[j];
      const double th = std::tanh(v / vs);
      const double f = Fc * th + a.viscous[j] * v;
      const double c = Fc * (1.0 - th * th) / vs + a.viscous[j];  // ∂f/∂v ≥ 0
      a.f_lin[j] = f;
      a.c_lin[j] = c;
      // Implicit part −c·v⁺ through MuJoCo's (implicit) dof damping, the rest explicitly.
      model_->dof_damping[d] = c;
      data_->qfrc_applied[d] = -(f - c * v);
    }
  }
  mj_step(model_, data_);
}

void MujocoPlant::advance(double dt) {
  // The plant steps in whole control periods; dt other than the configured period is rounded to substeps.
  const int steps = std::max(1, static_cast<int>(std::lround(dt / nominal_timestep_)));
  double h = nominal_timestep_;
  if (options_.period_jitter > 0.0) {  // this period lasts T + U(±jitter): the controller sees it in time()
    h = (steps * nominal_timestep_ + options_.period_jitter * (2.0 * unit_(loop_rng_) - 1.0)) / steps;
    model_->opt.timestep = h;
  }
  for (auto& a : arms_) {
    if (options_.latency_cycles > 0) {  // the command written this cycle acts from the next period on
      a.u = a.u_next;
      a.u_next = a.u_cmd;
      if (!elastic_)
        for (std::size_t j = 0; j < a.actuator_id.size(); ++j) data_->ctrl[a.actuator_id[j]] = a.u[j];
    }
    if (options_.load_friction > 0.0) a.tau_load = a.tau_link.cwiseAbs();
    a.tau_link.setZero();
  }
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
  last_period_ = steps * h;
  sampleSensors();
}

void MujocoPlant::applyForce(int body, const Eigen::Vector3d& force, const Eigen::Vector3d& point_world) {
  const Eigen::Vector3d com(data_->xipos + 3 * body);
  const Eigen::Vector3d torque = (point_world - com).cross(force);
  for (int k = 0; k < 3; ++k) {
    data_->xfrc_applied[6 * body + k] += force[k];
    data_->xfrc_applied[6 * body + 3 + k] += torque[k];
  }
}

void MujocoPlant::clearForces() { mju_zero(data_->xfrc_applied, 6 * model_->nbody); }

Eigen::Vector3d MujocoPlant::contactForceOn(int body) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& con = data_->contact[c];
    const int b1 = model_->geom_bodyid[con.geom1], b2 = model_->geom_bodyid[con.geom2];
    if (b1 != body && b2 != body) continue;
    mjtNum f[6];
    mj_contactForce(model_, data_, c, f);
    // f is in the contact frame (rows of con.frame: normal, tangents); it is the force geom1 exerts on geom2.
    Eigen::Vector3d fw = Eigen::Vector3d::Zero();
    for (int r = 0; r < 3; ++r)
      fw += f[r] * Eigen::Vector3d(con.frame[3 * r], con.frame[3 * r + 1], con.frame[3 * r + 2]);
    total += (b2 == body) ? fw : Eigen::Vector3d(-fw);
  }
  return total;
}

Eigen::Vector3d MujocoPlant::sitePosition(int site) const { return Eigen::Vector3d(data_->site_xpos + 3 * site); }

Eigen::Vector3d MujocoPlant::bodyPosition(int body) const { return Eigen::Vector3d(data_->xpos + 3 * body); }

Eigen::Matrix3d MujocoPlant::siteRotation(int site) const {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = data_->site_xmat[9 * site + 3 * r + c];
  return R;
}

std::uint64_t MujocoPlant::warnings() const {
  std::uint64_t n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += static_cast<std::uint64_t>(data_->warning[i].number);
  return n;
}

}  // namespace compliant
