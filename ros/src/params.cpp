#include "compliant_control_ros/params.hpp"

namespace compliant::ros_bridge {

namespace {

const char* typeName(XmlRpc::XmlRpcValue::Type t) {
  switch (t) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return "a boolean";
    case XmlRpc::XmlRpcValue::TypeInt: return "an integer";
    case XmlRpc::XmlRpcValue::TypeDouble: return "a number";
    case XmlRpc::XmlRpcValue::TypeString: return "a string";
    case XmlRpc::XmlRpcValue::TypeArray: return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct: return "a mapping";
    default: return "a value of another type";
  }
}

bool fetchParam(const ros::NodeHandle& nh, const std::string& name, XmlRpc::XmlRpcValue& v) {
  return nh.hasParam(name) && nh.getParam(name, v);
}

[[noreturn]] void wrongType(const ros::NodeHandle& nh, const std::string& name, const char* expected,
                            XmlRpc::XmlRpcValue& v) {
  throw NodeSetupError(nh.resolveName(name) + ": expected " + expected + ", got " + typeName(v.getType()) + " (" +
                       v.toXml().substr(0, 80) + ")");
}

}  // namespace

template <>
double param(const ros::NodeHandle& nh, const std::string& name, const double& fallback) {
  XmlRpc::XmlRpcValue v;
  if (!fetchParam(nh, name, v)) return fallback;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
  wrongType(nh, name, "a number", v);
}

template <>
int param(const ros::NodeHandle& nh, const std::string& name, const int& fallback) {
  XmlRpc::XmlRpcValue v;
  if (!fetchParam(nh, name, v)) return fallback;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
  wrongType(nh, name, "an integer", v);
}

template <>
bool param(const ros::NodeHandle& nh, const std::string& name, const bool& fallback) {
  XmlRpc::XmlRpcValue v;
  if (!fetchParam(nh, name, v)) return fallback;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeBoolean) return static_cast<bool>(v);
  wrongType(nh, name, "a boolean (true / false)", v);
}

template <>
std::string param(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback) {
  XmlRpc::XmlRpcValue v;
  if (!fetchParam(nh, name, v)) return fallback;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) return static_cast<std::string>(v);
  wrongType(nh, name, "a string", v);
}

bool numberListParam(const ros::NodeHandle& nh, const std::string& name, std::vector<double>& out) {
  XmlRpc::XmlRpcValue v;
  if (!fetchParam(nh, name, v)) return false;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) wrongType(nh, name, "a list of numbers", v);
  out.clear();
  for (int i = 0; i < v.size(); ++i) {
    XmlRpc::XmlRpcValue& e = v[i];
    if (e.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
      out.push_back(static_cast<double>(e));
    } else if (e.getType() == XmlRpc::XmlRpcValue::TypeInt) {
      out.push_back(static_cast<int>(e));
    } else {
      wrongType(nh, name + "[" + std::to_string(i) + "]", "a number", e);
    }
  }
  return true;
}

}  // namespace compliant::ros_bridge
