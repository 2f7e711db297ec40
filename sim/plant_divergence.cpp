// The plant's own check that its physics has not diverged (mujoco_plant.hpp, "Divergence"), after every MuJoCo
// step, and the SimError that names the cause.
//
// MuJoCo 2.2.2 (mj_checkPos / mj_checkVel / mj_checkAcc in mj_step) counts a NaN or a value beyond mjMAXVAL
// (1e10) in qpos, qvel or qacc in d->warning[mjWARN_BADQPOS / BADQVEL / BADQACC], with the offending index in
// lastinfo, and then resets the whole mjData (qpos0, zero velocities and forces, time 0) and steps on from
// there: a run would go on from a teleported arm with no error. Below 1e10 MuJoCo sees nothing, and a 1e9 N
// push drives the joints to thousands of rad/s within a few steps. So both are checked here: the three
// counters (any count since reset() is a divergence: the plant never recovers from one), and each arm joint's
// angle finite and speed within kMaxJointSpeed.
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "compliant/sim/mujoco_plant.hpp"
#include "mujoco_messages.hpp"

namespace compliant {
namespace {

// [rad/s] beyond anything a Gen3 joint can do (its limits are 0.87-1.4 rad/s; a free fall of the whole arm
// stays under 20 rad/s) and below any speed at which the 1 ms step still resolves the arm's motion.
constexpr double kMaxJointSpeed = 100.0;

std::string joinNames(const char* a, const char* b) { return std::string(a ? a : "?") + b; }

// The joint that owns qpos index `i` (qpos = true) or dof `i` (false), −1 if none.
int jointOf(const mjModel* m, int i, bool qpos) {
  if (!qpos) return i >= 0 && i < m->nv ? m->dof_jntid[i] : -1;
  int best = -1;
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_qposadr[j] <= i && (best < 0 || m->jnt_qposadr[j] > m->jnt_qposadr[best])) best = j;
  return best;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

}  // namespace

std::uint64_t MujocoPlant::warnings() const {
  std::uint64_t n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += static_cast<std::uint64_t>(data_->warning[i].number);
  return n;
}

const char* MujocoPlant::lastWarning() const { return messages_->last; }

void MujocoPlant::checkDivergence(double step_start) const {
  for (int w : {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC}) {
    if (data_->warning[w].number > 0) throwDivergence(step_start, w, -1, 0, 0.0);
  }
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    const PlantArm& a = arms_[i];
    for (std::size_t j = 0; j < a.qpos_adr.size(); ++j) {
      const double q = data_->qpos[a.qpos_adr[j]], v = data_->qvel[a.dof_adr[j]];
      if (!std::isfinite(q)) throwDivergence(step_start, -1, static_cast<int>(i), j, q);
      if (!(std::abs(v) <= kMaxJointSpeed)) throwDivergence(step_start, -1, static_cast<int>(i), j, v);
      const double vm = elastic_ ? a.rotor_dq[j] : data_->qvel[a.motor_dof_adr[j]];  // the rotor (= v if rigid)
      const double qm = elastic_ ? a.rotor_q[j] : a.rotor_qpos_adr.empty() ? q : data_->qpos[a.rotor_qpos_adr[j]];
      if (!std::isfinite(qm) || !(std::abs(vm) <= kMaxJointSpeed))
        throwDivergence(step_start, -1, static_cast<int>(i), j, std::isfinite(qm) ? vm : qm, true);
    }
  }
}

void MujocoPlant::throwDivergence(double step_start, int warning, int arm, std::size_t joint, double value,
                                  bool rotor) const {
  std::string what = "plant diverged in the step from t = " + number(step_start) + " s: ";
  if (warning >= 0) {
    const int info = data_->warning[warning].lastinfo;
    const int jnt = jointOf(model_, info, warning == mjWARN_BADQPOS);
    what += std::string("MuJoCo: ") + mju_warningText(warning, info);
    if (jnt >= 0) what += " (joint '" + joinNames(mj_id2name(model_, mjOBJ_JOINT, jnt), "'") + ")";
    what += "; MuJoCo has reset its state";
  } else {
    const PlantArm& a = arms_[static_cast<std::size_t>(arm)];
    const bool angle = !std::isfinite(value);
    what += "arm '" + a.description.name + "' joint '" + a.description.joint_names[joint] + "'" +
            (rotor ? " (its rotor)" : "") + (angle ? ": angle " : ": speed ") + number(value) +
            (angle ? " rad" : " rad/s, beyond " + number(kMaxJointSpeed) + " rad/s");
  }
  // The likeliest culprit of a blow-up: the largest external force on a body (none left after MuJoCo's reset).
  int body = -1;
  double largest = 0.0;
  for (int b = 0; b < model_->nbody; ++b) {
    const double f = std::sqrt(mju_dot3(data_->xfrc_applied + 6 * b, data_->xfrc_applied + 6 * b));
    if (f > largest) {
      largest = f;
      body = b;
    }
  }
  if (body >= 0) {
    what += "; largest external force " + number(largest) + " N on body '" +
            joinNames(mj_id2name(model_, mjOBJ_BODY, body), "'");
  }
  if (warning < 0 && messages_->last[0] != '\0') what += std::string("; MuJoCo's last warning: ") + messages_->last;
  throw SimError(what);
}

}  // namespace compliant
