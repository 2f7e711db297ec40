// Binding an arm to the MJCF (plant_binding.hpp): joints, actuators, rotors and spring tendons, and the model
// edits the options ask for.
#include "plant_binding.hpp"

#include <cstddef>
#include <string>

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

PlantArm bindArm(mjModel* m, const PlantOptions& o, const ArmDescription& desc, const std::string& path,
                 std::optional<bool> flexible_so_far) {
  PlantArm a;
  a.description = desc;
  const std::size_t n = desc.joint_names.size();
  a.coulomb = o.friction_scale * perJoint(o.coulomb, gen3DefaultCoulomb(), n, "coulomb");
  a.viscous = o.friction_scale * perJoint(o.viscous, gen3DefaultViscous(), n, "viscous");
  for (std::size_t j = 0; j < n; ++j) {
    const std::string& name = desc.joint_names[j];
    const int jid = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (jid < 0) throw SimError("MJCF has no joint '" + name + "' (arm '" + desc.name + "')");
    if (m->jnt_type[jid] != mjJNT_HINGE) throw SimError("MJCF joint '" + name + "' is not a hinge");
    a.joint_id.push_back(jid);
    a.qpos_adr.push_back(m->jnt_qposadr[jid]);
    a.dof_adr.push_back(m->jnt_dofadr[jid]);
    const std::string rotor_name = name + "_rotor";
    const int rid = mj_name2id(m, mjOBJ_JOINT, rotor_name.c_str());
    if (rid >= 0) {
      // Flexible joint: the motor drives the rotor hinge; a spring tendon couples it to the link.
      if (m->jnt_type[rid] != mjJNT_HINGE) throw SimError("MJCF joint '" + rotor_name + "' is not a hinge");
      if (actuatorOf(m, jid, name) >= 0) {
        throw SimError("flexible MJCF: link joint '" + name + "' must not have an actuator (its rotor has)");
      }
      const int act = actuatorOf(m, rid, rotor_name);
      if (act < 0) throw SimError("MJCF joint '" + rotor_name + "' has no actuator");
      a.actuator_id.push_back(act);
      a.rotor_joint_id.push_back(rid);
      a.rotor_qpos_adr.push_back(m->jnt_qposadr[rid]);
      a.motor_dof_adr.push_back(m->jnt_dofadr[rid]);
      a.tendon_id.push_back(springTendon(m, name, rid, jid));
    } else {
      const int act = actuatorOf(m, jid, name);
      if (act < 0) throw SimError("MJCF joint '" + name + "' has no actuator");
      a.actuator_id.push_back(act);
      a.motor_dof_adr.push_back(m->jnt_dofadr[jid]);
    }
  }
  const bool flexible = !a.rotor_joint_id.empty();
  if (flexible && a.rotor_joint_id.size() != n) {
    throw SimError("MJCF: arm '" + desc.name + "' mixes rigid and flexible joints");
  }
  if (flexible_so_far && flexible != *flexible_so_far) throw SimError("MJCF: some arms are flexible, some rigid");
  if (o.flexible_joints && !flexible) {
    throw SimError("plant.flexible_joints: '" + path + "' has no rotor hinges ('" + desc.joint_names[0] +
                   "_rotor') for arm '" + desc.name + "'");
  }
  if (o.rotor_inertia.size()) {
    const Eigen::VectorXd B = perJoint(o.rotor_inertia, o.rotor_inertia, n, "rotor_inertia");
    for (std::size_t j = 0; j < n; ++j) m->dof_armature[a.motor_dof_adr[j]] = B[j];
  }
  a.armature.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const int d = a.motor_dof_adr[j];
    a.armature[j] = m->dof_armature[d];
    // The simulator owns joint friction: anything the MJCF adds would be friction the sensor model misses.
    // (dof_damping of the motor dofs is rewritten every substep: the implicit part of the friction.)
    for (int dd : {d, a.dof_adr[j]}) {
      m->dof_frictionloss[dd] = 0.0;
      m->dof_damping[dd] = 0.0;
    }
  }
  if (o.elastic_joints) {
    if (flexible) throw SimError("plant.elastic_joints: '" + path + "' already has rotor hinges (use a rigid MJCF)");
    a.stiffness = perJoint(o.joint_stiffness, gen3DefaultJointStiffness(), n, "joint_stiffness");
    a.spring_damping = perJoint(o.joint_spring_damping, gen3DefaultSpringDamping(), n, "joint_spring_damping");
    for (std::size_t j = 0; j < n; ++j) {
      if (!(a.stiffness[j] > 0.0)) throw SimError("plant.joint_stiffness: expected > 0");
      if (!(a.spring_damping[j] >= 0.0)) throw SimError("plant.joint_spring_damping: expected >= 0");
      m->dof_armature[a.dof_adr[j]] = 0.0;  // B moves to the rotor the plant integrates
    }
  }
  if (flexible) {
    if (o.joint_stiffness.size()) {
      const Eigen::VectorXd K = perJoint(o.joint_stiffness, o.joint_stiffness, n, "joint_stiffness");
      for (std::size_t j = 0; j < n; ++j) {
        if (!(K[j] > 0.0)) throw SimError("plant.joint_stiffness: expected > 0");
        m->tendon_stiffness[a.tendon_id[j]] = K[j];
      }
    }
    if (o.joint_spring_damping.size()) {
      const Eigen::VectorXd D = perJoint(o.joint_spring_damping, o.joint_spring_damping, n, "joint_spring_damping");
      for (std::size_t j = 0; j < n; ++j) {
        if (!(D[j] >= 0.0)) throw SimError("plant.joint_spring_damping: expected >= 0");
        m->tendon_damping[a.tendon_id[j]] = D[j];
      }
    }
    a.stiffness.resize(n);
    a.spring_damping.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      const int t = a.tendon_id[j];
      if (!(m->tendon_stiffness[t] > 0.0)) {
        throw SimError("flexible MJCF: tendon of '" + desc.joint_names[j] + "' has no stiffness");
      }
      m->tendon_lengthspring[t] = 0.0;  // spring at rest when θ = q
      a.stiffness[j] = m->tendon_stiffness[t];
      a.spring_damping[j] = m->tendon_damping[t];
    }
  }
  // The gripper's driver: position actuators `<arm>_gripper…` on the fingers' slide joints (frank_pick.xml).
  const std::string gripper = desc.name + "_gripper";
  for (int g = 0; g < m->nu; ++g) {
    const char* name = mj_id2name(m, mjOBJ_ACTUATOR, g);
    if (name == nullptr || std::string(name).rfind(gripper, 0) != 0) continue;
    const int jid = m->actuator_trnid[2 * g];
    if (m->actuator_trntype[g] != mjTRN_JOINT || m->jnt_type[jid] != mjJNT_SLIDE || !m->actuator_ctrllimited[g])
      throw SimError(std::string("MJCF actuator '") + name + "': expected a ctrl-limited actuator on a slide joint");
    a.gripper_actuators.push_back(g);
    a.gripper_qpos_adr.push_back(m->jnt_qposadr[jid]);
    a.gripper_ctrl_max = m->actuator_ctrlrange[2 * g + 1];
  }
  a.u = a.tau_f = a.tau_link = a.dq_prev = a.f_lin = a.c_lin = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  a.u_cmd = a.u_next = a.torque_offset = a.torque_drift = a.anchor = a.q_enc = a.dq_filt = a.tau_load = a.u;
  if (o.elastic_joints) a.rotor_q = a.rotor_dq = a.u;
  a.breakaway = o.breakaway_ratio * a.coulomb;
  a.bristle_k = a.bristle_c = a.u;
  a.stuck.assign(n, 1);
  a.armed.assign(n, 0);
  return a;
}

}  // namespace compliant
