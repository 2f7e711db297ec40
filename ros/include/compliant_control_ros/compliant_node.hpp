// CompliantNode: compliant_control_node's set-up and threads.
//
//   robot_description (URDF) + ~controller_config (compliant_control YAML: options, gain profiles) + ~arms
//     → per arm: RobotModel (from robot_description), CompliantController, ArmRuntime, ArmInterface
//   ~backend (default "sim") → HardwareInterface (backend.hpp)
//   ControlLoop on the wall clock at ~loop_rate (1 kHz) in its own thread (runtime/, real-time safe)
//   SnapshotRecorder (the loop's cycle hook) → lock-free queue → publisher thread:
//     /joint_states (every ~joint_states_decimation-th cycle), per-arm state, the loop-clock mapping
//   one callback queue + spinner thread per arm (ArmInterface)
//
// Parameters are documented in ros/README.md and in config/frank_sim.yaml.
#pragma once

#include <ros/ros.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "compliant/core/error.hpp"
#include "compliant/runtime/control_loop.hpp"
#include "compliant/runtime/telemetry_logger.hpp"
#include "compliant/setup/controller_setup.hpp"
#include "compliant_control_ros/arm_interface.hpp"
#include "compliant_control_ros/backend.hpp"
#include "compliant_control_ros/loop_clock.hpp"
#include "compliant_control_ros/params.hpp"
#include "compliant_control_ros/snapshot.hpp"
#include "compliant_control_ros/state_publisher.hpp"

namespace compliant::ros_bridge {

// NodeSetupError (params.hpp) is thrown for any set-up problem (a parameter missing or wrong), with the
// parameter's name.

class CompliantNode {
 public:
  // Reads every parameter, builds models, controllers, runtimes, the backend and the loop. Throws
  // NodeSetupError, ConfigError, ModelError, BackendError, RuntimeError — all naming what is wrong.
  CompliantNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  ~CompliantNode();

  // Starts the loop thread, the publisher thread and every arm's interface.
  void start();
  // Stops everything (idempotent) and logs the loop statistics.
  void stop();
  // False once the loop has ended on its own (hardware failure, fault with ~stop_on_fault).
  bool loopRunning() const { return loop_ && loop_->running(); }
  StopReason loopStopReason() const { return loop_ ? loop_->stats().stop_reason : StopReason::kNone; }

 private:
  void publisherThread();

  ros::NodeHandle nh_, pnh_;
  ControllerSetup setup_;
  std::vector<std::unique_ptr<RobotModel>> models_;
  std::vector<std::unique_ptr<CompliantController>> controllers_;
  std::vector<std::unique_ptr<ArmRuntime>> runtimes_;
  std::unique_ptr<HardwareInterface> hardware_;
  std::unique_ptr<ControlLoop> loop_;
  std::unique_ptr<SnapshotRecorder> recorder_;
  std::vector<std::unique_ptr<PlanQuery>> plan_queries_;  // query_state, one per arm
  std::unique_ptr<TelemetryLogger> telemetry_;
  std::vector<std::unique_ptr<ArmInterface>> arms_;
  std::unique_ptr<JointStatesPublisher> joint_states_;
  LoopClock clock_;

  std::thread publisher_;
  std::atomic<bool> stop_publisher_{false}, stopping_{false};
  bool started_ = false, stopped_ = false;
  std::string backend_name_;
};

}  // namespace compliant::ros_bridge
