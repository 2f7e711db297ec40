// ReconfigureServer: the dynamic_reconfigure protocol, served from a parameter list built at runtime (the
// generated, compile-time-fixed dynamic_reconfigure::Server<ConfigType> cannot describe "one stiffness per
// joint of whatever arm was loaded"). Under its node handle's namespace it offers what
// `rosrun dynamic_reconfigure dynparam`, dynamic_reconfigure.client and rqt_reconfigure expect:
//   set_parameters         dynamic_reconfigure/Reconfigure service: merge, clamp, apply, answer the full config
//   parameter_descriptions dynamic_reconfigure/ConfigDescription, latched: groups, types, ranges, defaults
//   parameter_updates      dynamic_reconfigure/Config, latched: the current values after every change
// and mirrors the values on the parameter server (<namespace>/<name>), from which it also takes initial
// values at start(), as the generated servers do. Types: double, int, bool. Non-real-time; thread-safe.
#pragma once

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>

#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace compliant::ros_bridge {

struct ReconfigureParam {
  enum class Type { kDouble, kInt, kBool };
  std::string name;  // unique in the server
  Type type = Type::kDouble;
  double min = 0.0, max = 1.0;
  double value = 0.0;       // initial / default (bool: 0 or 1)
  std::string description;  // shown by rqt_reconfigure; include the unit
  std::string group;        // a group name from the server's list; empty = the root group "Default"
};

using ParamValues = std::map<std::string, double>;

class ReconfigureServer {
 public:
  // Called with the names that changed and every value after the change (already clamped). It may adjust
  // `values` (e.g. gains that follow from a blend value); returning false with `why` rejects the whole
  // request and restores the previous values.
  using Apply = std::function<bool(const std::vector<std::string>& changed, ParamValues& values, std::string& why)>;

  // `groups`: names of the groups below the root, in display order. Throws compliant::InvalidArgument for a
  // duplicate parameter, an unknown group or a range with min > max.
  ReconfigureServer(const ros::NodeHandle& nh, std::vector<std::string> groups, std::vector<ReconfigureParam> params,
                    Apply apply);

  // Takes initial values from the parameter server (those present there), applies them if any differ
  // from the defaults, then advertises the service and publishes the description and the first update.
  void start();

  // Values changed by someone else (a profile switch): stored, published, mirrored. Unknown names ignored.
  void setValues(const ParamValues& values);
  ParamValues values() const;
  const std::string& ns() const { return ns_; }

 private:
  bool onSet(dynamic_reconfigure::Reconfigure::Request& req, dynamic_reconfigure::Reconfigure::Response& res);
  dynamic_reconfigure::Config toConfig(const ParamValues& values) const;
  dynamic_reconfigure::ConfigDescription description() const;
  void publish(const std::vector<std::string>& changed);
  double clampTo(const ReconfigureParam& p, double v) const;
  const ReconfigureParam* find(const std::string& name) const;

  ros::NodeHandle nh_;
  std::string ns_;
  std::vector<std::string> groups_;
  std::vector<ReconfigureParam> params_;
  Apply apply_;
  mutable std::mutex mutex_;
  ParamValues values_;
  ros::ServiceServer service_;
  ros::Publisher descriptions_pub_, updates_pub_;
};

}  // namespace compliant::ros_bridge
