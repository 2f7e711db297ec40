#include "compliant/sim/mujoco_plant.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

namespace compliant {

Eigen::VectorXd gen3DefaultCoulomb() {
  Eigen::VectorXd v(7);
  v << 3.0, 3.0, 3.0, 3.0, 1.25, 1.25, 1.25;
  return v;
}

Eigen::VectorXd gen3DefaultViscous() {
  Eigen::VectorXd v(7);
  v << 2.416, 2.416, 2.416, 2.416, 1.1, 1.1, 1.1;
  return v;
}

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

// Adds a point mass to a body's inertial (mass, COM, principal inertia and its frame).
void addPointMass(mjModel* m, int b, double mass, const Eigen::Vector3d& com) {
  const double m1 = m->body_mass[b];
  const Eigen::Vector3d c1(m->body_ipos + 3 * b);
  const double total = m1 + mass;
  const Eigen::Vector3d c = (m1 * c1 + mass * com) / total;
  const Eigen::Quaterniond q1(m->body_iquat[4 * b], m->body_iquat[4 * b + 1], m->body_iquat[4 * b + 2],
                              m->body_iquat[4 * b + 3]);
  const Eigen::Matrix3d R1 = q1.normalized().toRotationMatrix();
  const Eigen::Vector3d d1 = c1 - c, d2 = com - c;
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d I = R1 * Eigen::Vector3d(m->body_inertia + 3 * b).asDiagonal() * R1.transpose() +
                      m1 * (d1.squaredNorm() * I3 - d1 * d1.transpose()) +
                      mass * (d2.squaredNorm() * I3 - d2 * d2.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  Eigen::Matrix3d V = eig.eigenvectors();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  const Eigen::Quaterniond q(V);
  m->body_mass[b] = total;
  for (int k = 0; k < 3; ++k) {
    m->body_ipos[3 * b + k] = c[k];
    m->body_inertia[3 * b + k] = std::max(eig.eigenvalues()[k], 1e-9);
  }
  m->body_iquat[4 * b] = q.w();
  m->body_iquat[4 * b + 1] = q.x();
  m->body_iquat[4 * b + 2] = q.y();
  m->body_iquat[4 * b + 3] = q.z();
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

std::string plantModelPath(const PlantOptions& options) {
  if (!options.flexible_joints) return options.model_path;
  if (!options.flexible_model_path.empty()) return options.flexible_model_path;
  const std::string& p = options.model_path;
  if (p.size() > 4 && p.compare(p.size() - 4, 4, ".xml") == 0) return p.substr(0, p.size() - 4) + "_flexible.xml";
  return p + "_flexible.xml";
}

MujocoPlant::MujocoPlant(const PlantOptions& options, std::vector<ArmDescription> arms)
    : options_(options), descriptions_(std::move(arms)), rng_(options.seed) {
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
  if (!(options_.control_period > 0.0)) throw SimError("plant.control_period: expected > 0");
  substeps_ = options_.substeps > 0
                  ? options_.substeps
                  : std::max(1, static_cast<int>(std::lround(options_.control_period / model_->opt.timestep)));
  model_->opt.timestep = options_.control_period / substeps_;
  model_->opt.integrator = options_.implicit_integrator ? mjINT_IMPLICIT : mjINT_EULER;
  if (!(options_.friction_scale >= 0.0)) throw SimError("plant.friction_scale: expected >= 0");
  if (!(options_.stribeck_velocity > 0.0)) throw SimError("plant.stribeck_velocity: expected > 0");

  for (const auto& p : options_.payloads) {
    if (p.body.empty()) continue;
    if (!(p.mass > 0.0)) throw SimError("plant.payload.mass: expected > 0 for body '" + p.body + "'");
    addPointMass(model_, bodyId(p.body), p.mass, p.com);
  }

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
    arms_.push_back(std::move(a));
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
  rng_.seed(options_.seed);
  noise_.reset();
}

void MujocoPlant::offsetBody(const std::string& body, const Eigen::Vector3d& offset) {
  const int b = bodyId(body);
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
    for (std::size_t j = 0; j < n; ++j) {
      s.q[j] = data_->qpos[a.qpos_adr[j]];
      s.dq[j] = data_->qvel[a.dof_adr[j]];
      double noise = 0.0;
      if (options_.torque_noise_std > 0.0) noise = options_.torque_noise_std * noise_(rng_);
      s.tau_J[j] = options_.torque_sign * a.tau_link[j] + noise;
    }
  }
  return true;
}

bool MujocoPlant::write(const std::vector<Eigen::VectorXd>& torques) {
  if (torques.size() != arms_.size()) return false;
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    if (torques[i].size() != arms_[i].u.size() || !torques[i].allFinite()) return false;
  }
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    PlantArm& a = arms_[i];
    a.u = torques[i];
    for (std::size_t j = 0; j < a.actuator_id.size(); ++j) data_->ctrl[a.actuator_id[j]] = a.u[j];
  }
  return true;
}

void MujocoPlant::substep() {
  const double vs = options_.stribeck_velocity;
  for (auto& a : arms_) {
    for (std::size_t j = 0; j < a.motor_dof_adr.size(); ++j) {
      const int d = a.motor_dof_adr[j];
      const double v = data_->qvel[d];
      const double th = std::tanh(v / vs);
      const double f = a.coulomb[j] * th + a.viscous[j] * v;
      const double c = a.coulomb[j] * (1.0 - th * th) / vs + a.viscous[j];  // ∂f/∂v ≥ 0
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
  const int steps = std::max(1, static_cast<int>(std::lround(dt / model_->opt.timestep)));
  const double h = model_->opt.timestep;
  for (auto& a : arms_) a.tau_link.setZero();
  for (int s = 0; s < steps; ++s) {
    for (auto& a : arms_) {
      for (std::size_t j = 0; j < a.motor_dof_adr.size(); ++j) a.dq_prev[j] = data_->qvel[a.motor_dof_adr[j]];
    }
    substep();
    for (auto& a : arms_) {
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
  }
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
