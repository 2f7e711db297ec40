// Hardware backends of compliant_control_node: what the control loop drives. The node asks a registry for
// the backend named by the parameter ~backend ("sim" by default) and runs runtime/'s ControlLoop against
// the HardwareInterface it returns, paced by the wall clock (ClockKind::kWall).
//
// A backend is a factory: (its parameters, the arms) → a HardwareInterface. The built-in one:
//   sim  — the MuJoCo plant of Frank (sim/MujocoPlant) in-process. Each loop cycle integrates exactly one
//          control period of physics, so the loop clock is the simulated time; the loop sleeps to wall-clock
//          deadlines, so that simulated time runs at the pace of real time (it falls behind only by the cycles
//          an overrun skips, which the node's clock mapping absorbs).
// A real robot driver implements HardwareInterface (read / write / time / advance, real-time safe, see
// runtime/hardware_interface.hpp) with clockKind() == kWall and registers a factory under its own name:
//   compliant::ros_bridge::registerBackend("gen3", [](const ros::NodeHandle& p, const auto& arms) {...});
// before the node builds its backend (e.g. from a static initialiser in a library linked into the node).
#pragma once

#include <ros/node_handle.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "compliant/control/controller_options.hpp"
#include "compliant/core/error.hpp"
#include "compliant/runtime/hardware_interface.hpp"

namespace compliant::ros_bridge {

// Thrown for set-up problems of a backend (unknown name, missing file, joints the hardware does not have).
class BackendError : public Error {
 public:
  using Error::Error;
};

// `params` is the backend's own parameter namespace (~<backend name>/, e.g. ~sim/); `arms` the arms the
// loop will drive, in loop order. The returned hardware must report exactly these arms, with these joints.
using BackendFactory = std::function<std::unique_ptr<HardwareInterface>(const ros::NodeHandle& params,
                                                                        const std::vector<ArmDescription>& arms)>;

// Non-real-time. Registering a name twice replaces the factory.
void registerBackend(const std::string& name, BackendFactory factory);
std::vector<std::string> registeredBackends();
// Throws BackendError naming the registered backends when `name` is unknown; whatever the factory throws
// otherwise.
std::unique_ptr<HardwareInterface> makeBackend(const std::string& name, const ros::NodeHandle& params,
                                               const std::vector<ArmDescription>& arms);

}  // namespace compliant::ros_bridge
