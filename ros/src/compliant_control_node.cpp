// compliant_control_node: the compliant controller of compliant_control behind ROS 1 topics, an action and
// dynamic_reconfigure (see compliant_control_ros/compliant_node.hpp and arm_interface.hpp).
#include <ros/ros.h>

#include <chrono>
#include <csignal>
#include <exception>
#include <thread>

#include "compliant_control_ros/compliant_node.hpp"

namespace {

// roslaunch ends nodes with SIGINT, then SIGTERM; both end the node cleanly: the loop is stopped and its
// statistics logged while ROS is still up, then ROS is shut down.
volatile std::sig_atomic_t g_signal = 0;
void onSignal(int sig) { g_signal = sig; }

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "compliant_control_node", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::unique_ptr<compliant::ros_bridge::CompliantNode> node;
  try {
    node = std::make_unique<compliant::ros_bridge::CompliantNode>(nh, pnh);
    node->start();
  } catch (const std::exception& e) {
    ROS_FATAL("compliant_control_node: set-up failed: %s", e.what());
    return 1;
  }
  ros::AsyncSpinner spinner(1);  // the global queue (nothing time-critical); every arm has its own queue and thread
  spinner.start();
  while (g_signal == 0 && ros::ok()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  node->stop();
  spinner.stop();
  const bool failed = node->loopStopReason() != compliant::StopReason::kRequested;
  node.reset();
  ros::shutdown();
  return failed ? 2 : 0;
}
