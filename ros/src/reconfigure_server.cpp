#include "compliant_control_ros/reconfigure_server.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "compliant/core/error.hpp"

namespace compliant::ros_bridge {

namespace {

const char* typeName(ReconfigureParam::Type t) {
  switch (t) {
    case ReconfigureParam::Type::kDouble: return "double";
    case ReconfigureParam::Type::kInt: return "int";
    case ReconfigureParam::Type::kBool: return "bool";
  }
  return "double";
}

}  // namespace

ReconfigureServer::ReconfigureServer(const ros::NodeHandle& nh, std::vector<std::string> groups,
                                     std::vector<ReconfigureParam> params, Apply apply)
    : nh_(nh),
      ns_(nh.getNamespace()),
      groups_(std::move(groups)),
      params_(std::move(params)),
      apply_(std::move(apply)) {
  std::set<std::string> names;
  for (const auto& p : params_) {
    if (!names.insert(p.name).second) throw InvalidArgument("ReconfigureServer: duplicate parameter '" + p.name + "'");
    if (!p.group.empty() && std::find(groups_.begin(), groups_.end(), p.group) == groups_.end())
      throw InvalidArgument("ReconfigureServer: parameter '" + p.name + "': unknown group '" + p.group + "'");
    if (!(p.min <= p.max)) throw InvalidArgument("ReconfigureServer: parameter '" + p.name + "': min > max");
    values_[p.name] = clampTo(p, p.value);
  }
}

double ReconfigureServer::clampTo(const ReconfigureParam& p, double v) const {
  if (p.type == ReconfigureParam::Type::kBool) return v != 0.0 ? 1.0 : 0.0;
  if (p.type == ReconfigureParam::Type::kInt) v = std::round(v);
  return std::min(p.max, std::max(p.min, v));
}

const ReconfigureParam* ReconfigureServer::find(const std::string& name) const {
  for (const auto& p : params_)
    if (p.name == name) return &p;
  return nullptr;
}

void ReconfigureServer::start() {
  std::vector<std::string> changed;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ParamValues proposed = values_;
    for (const auto& p : params_) {
      double v = 0.0;
      bool b = false;
      int i = 0;
      bool found = false;
      if (p.type == ReconfigureParam::Type::kBool) {
        if ((found = nh_.getParam(p.name, b))) v = b ? 1.0 : 0.0;
      } else if (nh_.getParam(p.name, v)) {
        found = true;
      } else if (nh_.getParam(p.name, i)) {
        found = true;
        v = i;
      }
      if (!found) continue;
      if (!std::isfinite(v)) {
        ROS_WARN("%s: parameter %s on the parameter server is not finite; ignored", ns_.c_str(), p.name.c_str());
        continue;
      }
      const double c = clampTo(p, v);
      if (c != v)
        ROS_WARN("%s: parameter %s = %g from the parameter server is outside [%g, %g]; using %g", ns_.c_str(),
                 p.name.c_str(), v, p.min, p.max, c);
      if (c != proposed[p.name]) {
        proposed[p.name] = c;
        changed.push_back(p.name);
      }
    }
    if (!changed.empty()) {
      std::string why;
      if (apply_(changed, proposed, why)) {
        values_ = proposed;
        ROS_INFO("%s: %zu parameter(s) taken from the parameter server", ns_.c_str(), changed.size());
      } else {
        ROS_ERROR("%s: parameters from the parameter server rejected: %s", ns_.c_str(), why.c_str());
        changed.clear();
      }
    }
  }
  descriptions_pub_ = nh_.advertise<dynamic_reconfigure::ConfigDescription>("parameter_descriptions", 1, true);
  updates_pub_ = nh_.advertise<dynamic_reconfigure::Config>("parameter_updates", 1, true);
  descriptions_pub_.publish(description());
  std::vector<std::string> all;
  for (const auto& p : params_) all.push_back(p.name);
  publish(all);
  service_ = nh_.advertiseService("set_parameters", &ReconfigureServer::onSet, this);
}

ParamValues ReconfigureServer::values() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return values_;
}

void ReconfigureServer::setValues(const ParamValues& values) {
  std::vector<std::string> changed;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& kv : values) {
      const ReconfigureParam* p = find(kv.first);
      if (p == nullptr || !std::isfinite(kv.second)) continue;
      const double c = clampTo(*p, kv.second);
      if (values_[p->name] != c) {
        values_[p->name] = c;
        changed.push_back(p->name);
      }
    }
  }
  if (!changed.empty()) publish(changed);
}

bool ReconfigureServer::onSet(dynamic_reconfigure::Reconfigure::Request& req,
                              dynamic_reconfigure::Reconfigure::Response& res) {
  std::vector<std::string> changed;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ParamValues proposed = values_;
    auto take = [&](const std::string& name, double v, const char* given_type) {
      const ReconfigureParam* p = find(name);
      if (p == nullptr) {
        ROS_WARN("%s: set_parameters: unknown parameter '%s' ignored", ns_.c_str(), name.c_str());
        return;
      }
      if (!std::isfinite(v)) {
        ROS_ERROR("%s: set_parameters: %s = %g is not finite; rejected, keeping %g", ns_.c_str(), name.c_str(), v,
                  proposed[name]);
        return;
      }
      if (p->type == ReconfigureParam::Type::kBool && std::string(given_type) == "double") {
        ROS_WARN("%s: set_parameters: %s is a bool, got a double; ignored", ns_.c_str(), name.c_str());
        return;
      }
      const double c = clampTo(*p, v);
      if (c != v)
        ROS_WARN("%s: set_parameters: %s = %g is outside [%g, %g]; clamped to %g", ns_.c_str(), name.c_str(), v, p->min,
                 p->max, c);
      if (c != proposed[name]) {
        proposed[name] = c;
        if (std::find(changed.begin(), changed.end(), name) == changed.end()) changed.push_back(name);
      }
    };
    for (const auto& d : req.config.doubles) take(d.name, d.value, "double");
    for (const auto& i : req.config.ints) take(i.name, i.value, "int");
    for (const auto& b : req.config.bools) take(b.name, b.value ? 1.0 : 0.0, "bool");
    for (const auto& s : req.config.strs)
      ROS_WARN("%s: set_parameters: string parameter '%s' is not one of this server's; ignored", ns_.c_str(),
               s.name.c_str());
    if (!changed.empty()) {
      std::string why;
      if (apply_(changed, proposed, why)) {
        // apply_ may have adjusted values that were not in the request (e.g. gains following a blend).
        for (const auto& kv : proposed)
          if (values_[kv.first] != kv.second && std::find(changed.begin(), changed.end(), kv.first) == changed.end())
            changed.push_back(kv.first);
        values_ = proposed;
      } else {
        ROS_ERROR("%s: set_parameters rejected: %s", ns_.c_str(), why.c_str());
        changed.clear();
      }
    }
    res.config = toConfig(values_);
  }
  if (!changed.empty()) publish(changed);
  return true;
}

dynamic_reconfigure::Config ReconfigureServer::toConfig(const ParamValues& values) const {
  dynamic_reconfigure::Config c;
  for (const auto& p : params_) {
    const double v = values.at(p.name);
    switch (p.type) {
      case ReconfigureParam::Type::kDouble: {
        dynamic_reconfigure::DoubleParameter d;
        d.name = p.name;
        d.value = v;
        c.doubles.push_back(d);
        break;
      }
      case ReconfigureParam::Type::kInt: {
        dynamic_reconfigure::IntParameter i;
        i.name = p.name;
        i.value = static_cast<int>(v);
        c.ints.push_back(i);
        break;
      }
      case ReconfigureParam::Type::kBool: {
        dynamic_reconfigure::BoolParameter b;
        b.name = p.name;
        b.value = v != 0.0;
        c.bools.push_back(b);
        break;
      }
    }
  }
  dynamic_reconfigure::GroupState root;
  root.name = "Default";
  root.state = true;
  root.id = 0;
  root.parent = 0;
  c.groups.push_back(root);
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    dynamic_reconfigure::GroupState s;
    s.name = groups_[g];
    s.state = true;
    s.id = static_cast<int>(g + 1);
    s.parent = 0;
    c.groups.push_back(s);
  }
  return c;
}

dynamic_reconfigure::ConfigDescription ReconfigureServer::description() const {
  dynamic_reconfigure::ConfigDescription d;
  std::vector<dynamic_reconfigure::Group> groups(groups_.size() + 1);
  groups[0].name = "Default";
  groups[0].type = "";
  groups[0].id = 0;
  groups[0].parent = 0;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    groups[g + 1].name = groups_[g];
    groups[g + 1].type = "";
    groups[g + 1].id = static_cast<int>(g + 1);
    groups[g + 1].parent = 0;
  }
  ParamValues mins, maxs, dflts;
  for (const auto& p : params_) {
    dynamic_reconfigure::ParamDescription pd;
    pd.name = p.name;
    pd.type = typeName(p.type);
    pd.level = 0;
    pd.description = p.description;
    pd.edit_method = "";
    std::size_t g = 0;
    if (!p.group.empty())
      g = static_cast<std::size_t>(std::find(groups_.begin(), groups_.end(), p.group) - groups_.begin()) + 1;
    groups[g].parameters.push_back(pd);
    mins[p.name] = p.min;
    maxs[p.name] = p.max;
    dflts[p.name] = clampTo(p, p.value);
  }
  d.groups = groups;
  d.min = toConfig(mins);
  d.max = toConfig(maxs);
  d.dflt = toConfig(dflts);
  return d;
}

void ReconfigureServer::publish(const std::vector<std::string>& changed) {
  if (!updates_pub_) return;  // not started yet: start() publishes everything
  ParamValues v = values();
  updates_pub_.publish(toConfig(v));
  // Mirror on the parameter server, as the generated servers do.
  for (const auto& name : changed) {
    const ReconfigureParam* p = find(name);
    if (p == nullptr) continue;
    if (p->type == ReconfigureParam::Type::kBool) {
      nh_.setParam(name, v[name] != 0.0);
    } else if (p->type == ReconfigureParam::Type::kInt) {
      nh_.setParam(name, static_cast<int>(v[name]));
    } else {
      nh_.setParam(name, v[name]);
    }
  }
}

}  // namespace compliant::ros_bridge
