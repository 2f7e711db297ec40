// compliant_control_node: the compliant controller of compliant_control behind ROS 1 topics, an action and
// dynamic_reconfigure (see compliant_control_ros/compliant_node.hpp and arm_interface.hpp).
#include <ros/ros.h>

#include <csignal>
#include <exception>

#include "compliant_control_ros/compliant_node.hpp"

namespace {

// roslaunch ends nodes with SIGINT, then SIGTERM; both end the node cleanly (loop stopped, stats logged).
void onSignal(int) { ros::requestShutdown(); }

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
  ros::spin();  // the global queue (nothing time-critical); every arm has its own queue and thread
  node->stop();
  const bool failed = node->loopStopReason() != compliant::StopReason::kRequested;
  node.reset();
  ros::shutdown();
  return failed ? 2 : 0;
}
