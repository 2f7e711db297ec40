#include "plant_model_edits.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "compliant/sim/mujoco_plant.hpp"

namespace compliant {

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

// The draws that make one robot: model mismatch, joint-stiffness and friction variation, sensor offsets and
// drift rates, in a fixed order from draw_seed (0: seed). With every knob at 0 nothing is drawn or changed.
void MujocoPlant::perturbModel() {
  const PlantOptions& o = options_;
  std::mt19937 rng(o.draw_seed != 0 ? o.draw_seed : o.seed);
  std::uniform_real_distribution<double> sym(-1.0, 1.0), unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto ballPoint = [&](double radius) {  // uniform in a ball
    Eigen::Vector3d d(normal(rng), normal(rng), normal(rng));
    d.normalize();
    return Eigen::Vector3d(radius * std::cbrt(unit(rng)) * d);
  };
  // The distributed gripper: the 2F-85's 0.9 kg as its base plus two finger linkages of 0.0612 kg each
  // (driver + coupler + spring link + follower + pad, [MM] 2f85.xml, fact sheet §6.2), each lumped midway
  // between the knuckle pivots (z 0.055 m) and the pads (z 0.130 m), 40 mm either side of the axis (§6.3).
  if (o.distributed_gripper) {
    constexpr double kFinger = 0.0612;
    for (const std::string& name : o.gripper_bodies) {
      const int b = bodyId(name);
      const double m = model_->body_mass[b];
      if (!(m > 2.0 * kFinger)) throw SimError("plant.distributed_gripper: body '" + name + "' is too light");
      const double base = m - 2.0 * kFinger;
      for (int k = 0; k < 3; ++k) model_->body_inertia[3 * b + k] *= base / m;
      model_->body_mass[b] = base;
      addPointMass(model_, b, kFinger, Eigen::Vector3d(0.0, 0.04, 0.095));
      addPointMass(model_, b, kFinger, Eigen::Vector3d(0.0, -0.04, 0.095));
    }
  }
  // Per moving link (and gripper): mass, COM, principal inertia; then the cable mass.
  std::vector<int> bodies;
  for (const PlantArm& a : arms_)
    for (int jid : a.joint_id) bodies.push_back(model_->jnt_bodyid[jid]);
  if (o.distributed_gripper || o.mass_variation > 0.0 || o.inertia_variation > 0.0 || o.com_offset > 0.0) {
    for (const std::string& name : o.gripper_bodies) {
      const int b = mj_name2id(model_, mjOBJ_BODY, name.c_str());
      if (b >= 0) bodies.push_back(b);
    }
  }
  if (o.mass_variation > 0.0 || o.com_offset > 0.0 || o.inertia_variation > 0.0) {
    for (int b : bodies) {
      const double fm = 1.0 + o.mass_variation * sym(rng);
      model_->body_mass[b] *= fm;
      const Eigen::Vector3d dc = ballPoint(o.com_offset);
      Eigen::Vector3d I;
      for (int k = 0; k < 3; ++k) I[k] = model_->body_inertia[3 * b + k] * fm * (1.0 + o.inertia_variation * sym(rng));
      // A physical inertia obeys the triangle inequality: shrink a moment that the draw pushed beyond it.
      for (int k = 0; k < 3; ++k) I[k] = std::min(I[k], I[(k + 1) % 3] + I[(k + 2) % 3]);
      for (int k = 0; k < 3; ++k) {
        model_->body_ipos[3 * b + k] += dc[k];
        model_->body_inertia[3 * b + k] = I[k];
      }
    }
  }
  if (o.cable_mass > 0.0) {
    for (const PlantArm& a : arms_) {
      for (int jid : a.joint_id) {
        const int b = model_->jnt_bodyid[jid];
        const double mass = 2.0 * o.cable_mass * unit(rng);
        const Eigen::Vector3d at = Eigen::Vector3d(model_->body_ipos + 3 * b) + ballPoint(0.04);
        if (mass > 0.0) addPointMass(model_, b, mass, at);
      }
    }
  }
  for (PlantArm& a : arms_) {
    const std::size_t n = a.joint_id.size();
    const bool springs = !a.tendon_id.empty() || elastic_;
    if (springs && o.joint_stiffness_high > 0.0) {
      // One plausible Gen3: each joint's K_s anywhere in the range, log-uniform (no decade favoured).
      const double lo = std::log(o.joint_stiffness_low), span = std::log(o.joint_stiffness_high) - lo;
      for (std::size_t j = 0; j < n; ++j) a.stiffness[j] = std::exp(lo + span * unit(rng));
    } else if (springs && o.joint_stiffness_variation > 0.0) {
      for (std::size_t j = 0; j < n; ++j) a.stiffness[j] *= 1.0 + o.joint_stiffness_variation * sym(rng);
    }
    if (springs && o.joint_spring_damping_ratio > 0.0) {
      // D_s from a damping ratio of the rotor on its spring (link held): ζ_s = D_s / (2·√(K_s·B)).
      for (std::size_t j = 0; j < n; ++j)
        a.spring_damping[j] = 2.0 * o.joint_spring_damping_ratio * std::sqrt(a.stiffness[j] * a.armature[j]);
    }
    if (!a.tendon_id.empty()) {
      for (std::size_t j = 0; j < n; ++j) {
        model_->tendon_stiffness[a.tendon_id[j]] = a.stiffness[j];
        model_->tendon_damping[a.tendon_id[j]] = a.spring_damping[j];
      }
    }
    if (o.friction_variation > 0.0) {
      for (std::size_t j = 0; j < n; ++j) {
        const double fc = 1.0 + o.friction_variation * sym(rng);
        a.coulomb[j] *= fc;
        a.breakaway[j] *= fc;
        a.viscous[j] *= 1.0 + o.friction_variation * sym(rng);
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (o.torque_offset_std > 0.0) a.torque_offset[j] = o.torque_offset_std * normal(rng);
      if (o.torque_drift_std > 0.0) a.torque_drift[j] = o.torque_drift_std * normal(rng);
      a.bristle_k[j] = a.breakaway[j] / o.presliding;  // the damper is set in reset(), at the configuration
    }
  }
}

}  // namespace compliant
