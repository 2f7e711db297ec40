// MujocoPlant (mujoco_plant.hpp): loading and configuring the plant, reset, the command path (lost cycles,
// latency, jitter) and one period of advance(), forces and poses. The arm binding is plant_binding.cpp, the
// joint physics plant_joint_physics.cpp, the sensors plant_sensors.cpp, the model draws plant_model_edits.cpp.
#include "compliant/sim/mujoco_plant.hpp"

#include "mujoco_messages.hpp"
#include "plant_binding.hpp"
#include "plant_model_edits.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace compliant {

MujocoPlant::MujocoPlant(const PlantOptions& options, std::vector<ArmDescription> arms)
    : options_(options), descriptions_(std::move(arms)), rng_(options.seed), loop_rng_(options.seed ^ 0x9e3779b9u) {
  installMujocoMessageHandlers();  // before anything MuJoCo could warn about
  messages_ = std::make_unique<MujocoMessages>();
  const MujocoMessageScope scope(messages_.get());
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
    std::optional<bool> flexible_so_far;
    if (!arms_.empty()) flexible_so_far = flexible_;
    arms_.push_back(bindArm(model_, options_, desc, path, flexible_so_far));
    flexible_ = !arms_.back().rotor_joint_id.empty();
  }
  perturbModel();
  for (const auto& p : options_.payloads) {
    if (p.body.empty()) continue;
    if (!(p.mass > 0.0)) throw SimError("plant.payload.mass: expected > 0 for body '" + p.body + "'");
    addPointMass(model_, bodyId(p.body), p.mass, p.com);
  }
  body_pos0_.assign(model_->body_pos, model_->body_pos + 3 * model_->nbody);
  gripper_speed_.assign(arms_.size(), kGripperSpeed);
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
  const MujocoMessageScope scope(messages_.get());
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
  for (auto& a : arms_) {  // the gripper's driver holds the opening it starts at (the keyframe's ctrl)
    if (!a.gripper_actuators.empty()) a.gripper_target = data_->ctrl[a.gripper_actuators.front()];
  }
  gripper_speed_.assign(arms_.size(), kGripperSpeed);
  for (auto& a : arms_) {
    // The actuator was holding the arm before the first command: with latency, the first period gets g(q).
    a.u_cmd = options_.latency_cycles > 0 ? a.tau_link : a.u;
    a.u_next = a.u_cmd;
    a.tau_load = a.tau_link.cwiseAbs();
  }
  resetFriction();
  model_->opt.timestep = nominal_timestep_;
  last_period_ = 0.0;
  lost_cycles_ = 0;
  sensors_sampled_ = false;
  sampleSensors();
  rng_.seed(options_.seed);
  noise_.reset();
  loop_rng_.seed(options_.seed ^ 0x9e3779b9u);
  unit_.reset();
  diverged_ = false;
}

void MujocoPlant::setGripper(std::size_t arm, double opening, double speed) {
  if (!hasGripper(arm) || !std::isfinite(opening) || !(speed > 0.0)) return;
  PlantArm& a = arms_[arm];
  a.gripper_target = std::clamp(0.5 * opening, 0.0, a.gripper_ctrl_max);
  gripper_speed_[arm] = speed;
}

double MujocoPlant::gripperOpening(std::size_t arm) const {
  double opening = 0.0;  // each slide is one pad's distance from the axis
  if (hasGripper(arm))
    for (int adr : arms_[arm].gripper_qpos_adr) opening += data_->qpos[adr];
  return opening;
}

void MujocoPlant::offsetBody(int b, const Eigen::Vector3d& offset) {
  if (b < 0 || b >= model_->nbody) return;
  for (int k = 0; k < 3; ++k) model_->body_pos[3 * b + k] = body_pos0_[3 * b + k] + offset[k];
  const MujocoMessageScope scope(messages_.get());
  mj_forward(model_, data_);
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

void MujocoPlant::advance(double dt) {
  if (diverged_) throw SimError(divergence_);
  const MujocoMessageScope scope(messages_.get());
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
  // The gripper's driver moves its position target at its speed (half of it per pad): the pads close on a
  // part at that speed, then squeeze with the actuator's force limit.
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    const PlantArm& a = arms_[i];
    const double step = 0.5 * gripper_speed_[i] * steps * h;
    for (int act : a.gripper_actuators) {
      double& c = data_->ctrl[act];
      c += std::clamp(a.gripper_target - c, -step, step);
    }
  }
  try {
    integratePeriod(steps, h);
  } catch (const SimError& e) {  // a divergence, or a MuJoCo error: this mjData is spoilt until reset()
    diverged_ = true;
    divergence_ = e.what();
    throw;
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

namespace {
// The force of contact c that geom1 exerts on geom2, world frame [N] (mj_contactForce gives it in the contact
// frame, whose rows are the normal and the tangents).
Eigen::Vector3d contactForceWorld(const mjModel* m, const mjData* d, int c) {
  const mjContact& con = d->contact[c];
  mjtNum f[6];
  mj_contactForce(m, d, c, f);
  Eigen::Vector3d fw = Eigen::Vector3d::Zero();
  for (int r = 0; r < 3; ++r)
    fw += f[r] * Eigen::Vector3d(con.frame[3 * r], con.frame[3 * r + 1], con.frame[3 * r + 2]);
  return fw;
}
}  // namespace

Eigen::Vector3d MujocoPlant::contactForceOn(int body) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& con = data_->contact[c];
    const int b1 = model_->geom_bodyid[con.geom1], b2 = model_->geom_bodyid[con.geom2];
    if (b1 != body && b2 != body) continue;
    const Eigen::Vector3d fw = contactForceWorld(model_, data_, c);
    total += (b2 == body) ? fw : Eigen::Vector3d(-fw);
  }
  return total;
}

Eigen::Vector3d MujocoPlant::contactForceBetween(int body, int other) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& con = data_->contact[c];
    const int b1 = model_->geom_bodyid[con.geom1], b2 = model_->geom_bodyid[con.geom2];
    if (!((b1 == body && b2 == other) || (b1 == other && b2 == body))) continue;
    const Eigen::Vector3d fw = contactForceWorld(model_, data_, c);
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

}  // namespace compliant