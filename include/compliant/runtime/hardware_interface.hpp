// HardwareInterface: the narrow boundary between the control loop and whatever moves the arms — a real
// robot's driver, the MuJoCo plant (sim/), or MockHardware (tests). In the style of libfranka's
// RobotControl: the loop reads a state, computes, writes a command, once per period.
//
// One loop drives both kinds of plant with the same code path:
//   ClockKind::kSimulated — time() is the plant's simulated clock. advance(dt) integrates the physics over
//                           one period with the torques last written. The loop never sleeps: it runs as
//                           fast as the computation allows.
//   ClockKind::kWall      — time() follows CLOCK_MONOTONIC (or the robot's own clock). advance(dt) is
//                           usually a no-op (time passes by itself); the loop sleeps to the next absolute
//                           deadline with clock_nanosleep(TIMER_ABSTIME).
// Per cycle the loop calls, in order: read(), time(), write(), advance(period).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "compliant/core/joint_state.hpp"

namespace compliant {

enum class ClockKind { kSimulated, kWall };
const char* toString(ClockKind kind);

// What the loop needs to know about one arm of the hardware, fixed for the hardware's lifetime.
struct ArmDescription {
  std::string name;                      // e.g. "left"; matches the arm's ArmRuntime
  std::vector<std::string> joint_names;  // (n) in the order read() and write() use
};

class HardwareInterface {
 public:
  virtual ~HardwareInterface() = default;

  // ---- Non-real-time ----
  virtual const std::vector<ArmDescription>& arms() const = 0;
  virtual ClockKind clockKind() const = 0;

  // ---- Real-time safe: no allocation, no lock, no exception, no I/O ----
  // Fills states[i] for arm i. `states` is preallocated by the caller: one JointState per arm, each with
  // vectors of that arm's joint count (q [rad], dq [rad/s], tau_J [N·m] in the robot's sign convention).
  // Returns false when the state could not be obtained this cycle (states then keep the last values).
  virtual bool read(std::vector<JointState>& states) = 0;
  // Sends torques[i] (n_i) [N·m] to arm i. Returns false if the command was refused.
  virtual bool write(const std::vector<Eigen::VectorXd>& torques) = 0;
  // Time on the hardware's clock [s]; non-decreasing.
  virtual double time() const = 0;
  // Lets the plant move on by dt [s] under the last command (simulated plants integrate their physics;
  // a real robot normally does nothing here). The one exception to "no exception": a simulated plant whose
  // physics diverged throws its SimError here (ControlLoop::run passes it to its caller; a wall-clock backend
  // catches it, and the plant's read() then fails, so the loop stops as on lost hardware).
  virtual void advance(double dt) = 0;
};

}  // namespace compliant
