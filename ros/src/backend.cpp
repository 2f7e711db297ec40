#include "compliant_control_ros/backend.hpp"

#include "compliant_control_ros/params.hpp"

#include <map>
#include <mutex>
#include <sstream>

#ifdef COMPLIANT_ROS_HAVE_SIM
#include <geometry_msgs/WrenchStamped.h>
#include <ros/console.h>

#include "compliant/runtime/latest_value.hpp"
#include "compliant/sim/mujoco_plant.hpp"
#endif

namespace compliant::ros_bridge {

namespace {

std::mutex& registryMutex() {
  static std::mutex m;
  return m;
}

std::map<std::string, BackendFactory>& registry();

#ifdef COMPLIANT_ROS_HAVE_SIM
// The MuJoCo plant behind a wall-clock HardwareInterface: the loop paces it at real time, one control
// period of physics per cycle (see backend.hpp).
//
// ~sim/push (geometry_msgs/WrenchStamped): an external push on the simulated robot (a person's hand, an
// obstacle), e.g. to see collision monitoring react. header.frame_id names an MJCF body (right_bracelet_link,
// ...); wrench.force [N] and wrench.torque [N·m], world frame, act at that body's frame origin until the next
// message (all zero: released). The subscriber runs on the node's global callback queue (one spinner thread:
// the single producer); the loop takes the latest push in advance(), before the physics step.
class SimBackend final : public HardwareInterface {
 public:
  SimBackend(const PlantOptions& options, const std::vector<ArmDescription>& arms, const std::string& keyframe,
             const std::vector<Eigen::VectorXd>& q0, const ros::NodeHandle& params)
      : plant_(options, arms) {
    plant_.reset(keyframe, q0);
    ros::NodeHandle nh(params);
    push_sub_ = nh.subscribe("push", 10, &SimBackend::onPush, this);
  }
  const std::vector<ArmDescription>& arms() const override { return plant_.arms(); }
  ClockKind clockKind() const override { return ClockKind::kWall; }
  bool read(std::vector<JointState>& states) override { return plant_.read(states); }
  bool write(const std::vector<Eigen::VectorXd>& torques) override { return plant_.write(torques); }
  double time() const override { return plant_.time(); }
  void advance(double dt) override {
    if (push_.fetch()) {  // xfrc_applied persists over steps: set once per change
      const Push& p = push_.current();
      plant_.clearForces();
      if (p.body >= 0) {
        plant_.applyForce(p.body, p.force, plant_.bodyPosition(p.body));
        for (int k = 0; k < 3; ++k) plant_.data()->xfrc_applied[6 * p.body + 3 + k] += p.torque[k];
      }
    }
    // A diverged simulation throws (MujocoPlant::advance): here that would end the loop thread, and the node
    // with it. Caught, the plant refuses every later read(), so the loop stops as on any lost hardware
    // (StopReason::kHardwareRead after max_consecutive_read_failures) and the node reports it; the cause is
    // logged once.
    try {
      plant_.advance(dt);
    } catch (const SimError& e) {
      if (!diverged_) ROS_ERROR("sim backend: %s; the control loop stops", e.what());
      diverged_ = true;
    }
  }

 private:
  bool diverged_ = false;  // loop thread only
  struct Push {
    int body = -1;  // MJCF body id; -1: no push
    Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  };

  void onPush(const geometry_msgs::WrenchStamped::ConstPtr& msg) {
    Push& p = push_.draft();
    p.force = {msg->wrench.force.x, msg->wrench.force.y, msg->wrench.force.z};
    p.torque = {msg->wrench.torque.x, msg->wrench.torque.y, msg->wrench.torque.z};
    if (!p.force.allFinite() || !p.torque.allFinite()) {
      ROS_ERROR("sim backend: push refused: the wrench is not finite");
      return;
    }
    const bool release = p.force.isZero(0.0) && p.torque.isZero(0.0);
    try {
      p.body = release ? -1 : plant_.bodyId(msg->header.frame_id);
    } catch (const SimError& e) {
      ROS_ERROR("sim backend: push refused: header.frame_id '%s' is not a body of the MJCF model (%s)",
                msg->header.frame_id.c_str(), e.what());
      return;
    }
    push_.publish();
    ROS_INFO("sim backend: push %s", release ? "released" : ("on " + msg->header.frame_id).c_str());
  }

  MujocoPlant plant_;
  LatestValue<Push> push_;
  ros::Subscriber push_sub_;
};

// ~sim/preset: realistic (default, as every scenario), ideal or a stress preset (sim/README.md).
PlantOptions simPreset(const ros::NodeHandle& p) {
  PlantOptions o;
  o.preset = param<std::string>(p, "preset", "realistic");
  try {
    applyPlantPreset(o, plantPresetFromString(o.preset));
  } catch (const SimError& e) {
    throw BackendError("sim backend: " + p.resolveName("preset") + ": expected one of " + plantPresetNames() +
                       ", got '" + o.preset + "'");
  }
  return o;
}

std::unique_ptr<HardwareInterface> makeSim(const ros::NodeHandle& p, const std::vector<ArmDescription>& arms) {
  PlantOptions o = simPreset(p);
  // Typed reads (params.hpp): a parameter of the wrong type stops the node naming it.
  o.model_path = param<std::string>(p, "model", "");
  if (o.model_path.empty())
    throw BackendError("sim backend: parameter " + p.resolveName("model") + " (the MJCF file) is not set");
  o.control_period = param(p, "control_period", 0.001);
  o.substeps = param(p, "substeps", 0);
  o.friction_scale = param(p, "friction_scale", 1.0);
  o.torque_noise_std = param(p, "torque_noise_std", 0.0);
  o.torque_sign = param(p, "torque_sign", -1.0);
  const int seed = param(p, "seed", 1);
  if (seed < 0) throw BackendError("sim backend: " + p.resolveName("seed") + ": expected an integer >= 0");
  o.seed = static_cast<std::uint32_t>(seed);
  const std::string keyframe = param<std::string>(p, "keyframe", "home");
  // Optional start configuration per arm: ~sim/initial_positions/<arm>: [q_1, ..., q_n] [rad].
  std::vector<Eigen::VectorXd> q0(arms.size());
  for (std::size_t i = 0; i < arms.size(); ++i) {
    std::vector<double> q;  // finite and within the joint limits: checked by the node, which has the model
    if (numberListParam(p, "initial_positions/" + arms[i].name, q)) {
      if (q.size() != arms[i].joint_names.size()) {
        std::ostringstream s;
        s << "sim backend: " << p.resolveName("initial_positions/" + arms[i].name) << ": expected "
          << arms[i].joint_names.size() << " values, got " << q.size();
        throw BackendError(s.str());
      }
      q0[i] = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
    }
  }
  try {
    return std::make_unique<SimBackend>(o, arms, keyframe, q0, p);
  } catch (const SimError& e) {
    throw BackendError(std::string("sim backend: ") + e.what());
  }
}
#endif

std::map<std::string, BackendFactory>& registry() {
  static std::map<std::string, BackendFactory> r = [] {
    std::map<std::string, BackendFactory> m;
#ifdef COMPLIANT_ROS_HAVE_SIM
    m["sim"] = makeSim;
#endif
    return m;
  }();
  return r;
}

}  // namespace

void registerBackend(const std::string& name, BackendFactory factory) {
  std::lock_guard<std::mutex> lock(registryMutex());
  registry()[name] = std::move(factory);
}

std::vector<std::string> registeredBackends() {
  std::lock_guard<std::mutex> lock(registryMutex());
  std::vector<std::string> names;
  for (const auto& kv : registry()) names.push_back(kv.first);
  return names;
}

std::unique_ptr<HardwareInterface> makeBackend(const std::string& name, const ros::NodeHandle& params,
                                               const std::vector<ArmDescription>& arms) {
  BackendFactory factory;
  {
    std::lock_guard<std::mutex> lock(registryMutex());
    const auto it = registry().find(name);
    if (it == registry().end()) {
      std::string known;
      for (const auto& kv : registry()) known += (known.empty() ? "" : ", ") + kv.first;
      throw BackendError("unknown backend '" + name +
                         "'; registered backends: " + (known.empty() ? "none (built without the simulator)" : known));
    }
    factory = it->second;
  }
  std::unique_ptr<HardwareInterface> hw = factory(params, arms);
  if (!hw) throw BackendError("backend '" + name + "' returned no hardware");
  if (hw->arms().size() != arms.size())
    throw BackendError("backend '" + name + "' reports " + std::to_string(hw->arms().size()) + " arms, expected " +
                       std::to_string(arms.size()));
  if (hw->clockKind() != ClockKind::kWall)
    throw BackendError("backend '" + name + "' must run on the wall clock (ClockKind::kWall)");
  return hw;
}

}  // namespace compliant::ros_bridge
