// Node parameters read with a type check: a parameter that is absent takes its default, one of another
// type stops the node with NodeSetupError naming it ("expected a number, got a string"), where
// ros::NodeHandle::param() would quietly return the default (`loop_rate: "fast"` became 1000 Hz).
// Doubles accept integer values. Non-real-time.
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "compliant/core/error.hpp"

namespace compliant::ros_bridge {

// Thrown for any set-up problem of the node (a parameter missing or wrong), with the parameter's name.
class NodeSetupError : public Error {
 public:
  using Error::Error;
};

// T: double, int, bool or std::string.
template <typename T>
T param(const ros::NodeHandle& nh, const std::string& name, const T& fallback);

// A list of numbers (integers accepted) into `out`; false (out untouched) when the parameter is absent.
bool numberListParam(const ros::NodeHandle& nh, const std::string& name, std::vector<double>& out);

}  // namespace compliant::ros_bridge
