#include "compliant_control_ros/conversions.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace compliant::ros_bridge {

namespace {

bool finite(double x) { return std::isfinite(x); }

int indexOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string asciiText(const std::string& text) {
  static const struct {
    const char* utf8;
    const char* ascii;
  } kSpelled[] = {{"\u2265", ">="},  {"\u2264", "<="}, {"\u00d7", "x"},  {"\u00b2", "^2"}, {"\u00b3", "^3"},
                  {"\u2212", "-"},   {"\u2192", "->"}, {"\u00b7", "*"},  {"\u2014", "--"}, {"\u2013", "-"},
                  {"\u2026", "..."}, {"\u00b5", "u"},  {"\u03c0", "pi"}, {"\u2260", "!="}, {"\u00b1", "+/-"}};
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += text[i++];
      continue;
    }
    bool spelled = false;
    for (const auto& s : kSpelled) {
      const std::size_t len = std::char_traits<char>::length(s.utf8);
      if (text.compare(i, len, s.utf8) == 0) {
        out += s.ascii;
        i += len;
        spelled = true;
        break;
      }
    }
    if (spelled) continue;
    out += '?';  // one '?' per UTF-8 sequence: skip its continuation bytes
    ++i;
    while (i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) ++i;
  }
  return out;
}

Check toJointTrajectory(const trajectory_msgs::JointTrajectory& msg, const std::vector<std::string>& arm_joints,
                        double start_time, bool allow_partial, JointTrajectory& out) {
  out = JointTrajectory();
  if (msg.joint_names.empty() && !msg.points.empty())
    return Check::fail(Check::kInvalidJoints,
                       "joint_names is empty but the trajectory has " + std::to_string(msg.points.size()) + " points");
  std::vector<std::string> unknown, duplicate;
  for (std::size_t i = 0; i < msg.joint_names.size(); ++i) {
    if (indexOf(arm_joints, msg.joint_names[i]) < 0) unknown.push_back(msg.joint_names[i]);
    for (std::size_t k = 0; k < i; ++k)
      if (msg.joint_names[k] == msg.joint_names[i]) duplicate.push_back(msg.joint_names[i]);
  }
  if (!unknown.empty())
    return Check::fail(Check::kInvalidJoints, "unknown joint name(s) " + joinNames(unknown) +
                                                  "; this arm's joints are " + joinNames(arm_joints));
  if (!duplicate.empty()) return Check::fail(Check::kInvalidJoints, "duplicate joint name(s) " + joinNames(duplicate));
  if (!allow_partial && !msg.points.empty()) {
    std::vector<std::string> missing;
    for (const auto& j : arm_joints)
      if (indexOf(msg.joint_names, j) < 0) missing.push_back(j);
    if (!missing.empty())
      return Check::fail(Check::kInvalidJoints,
                         "missing joint(s) " + joinNames(missing) +
                             " (every joint of the arm must be named; set ~allow_partial_joints_goal to change that)");
  }
  out.joint_names = msg.joint_names;
  out.start_time = start_time;
  out.points.resize(msg.points.size());
  for (std::size_t k = 0; k < msg.points.size(); ++k) {
    const auto& p = msg.points[k];
    auto& q = out.points[k];
    q.time_from_start = p.time_from_start.toSec();
    q.positions = p.positions;
    q.velocities = p.velocities;
    q.accelerations = p.accelerations;
    if (!p.accelerations.empty() && p.velocities.empty()) {
      // The follower needs velocities for a quintic; JointTrajectoryController also ignores such accelerations.
      q.accelerations.clear();
    }
  }
  return {};
}

Check toSetpoint(const trajectory_msgs::JointTrajectoryPoint& msg, const std::vector<std::string>& arm_joints,
                 const InputLimits& lim, StreamSetpoint& out) {
  const std::size_t n = arm_joints.size();
  if (msg.positions.size() != n)
    return Check::fail(Check::kInvalidGoal, "positions: expected " + std::to_string(n) + " values (" +
                                                joinNames(arm_joints) + "), got " +
                                                std::to_string(msg.positions.size()));
  if (!msg.velocities.empty() && msg.velocities.size() != n)
    return Check::fail(Check::kInvalidGoal, "velocities: expected 0 or " + std::to_string(n) + " values, got " +
                                                std::to_string(msg.velocities.size()));
  const double tfs = msg.time_from_start.toSec();
  if (!(tfs >= 0.0) || !finite(tfs))
    return Check::fail(Check::kInvalidGoal, "time_from_start: expected >= 0, got " + std::to_string(tfs) + " s");
  for (std::size_t j = 0; j < n; ++j) {
    const double x = msg.positions[j];
    if (!finite(x)) return Check::fail(Check::kInvalidGoal, "positions of joint '" + arm_joints[j] + "': not finite");
    if (!lim.continuous[j] && (x < lim.lower[j] + lim.position_margin || x > lim.upper[j] - lim.position_margin)) {
      std::ostringstream s;
      s << "positions of joint '" << arm_joints[j] << "': " << x << " rad beyond the limits [" << lim.lower[j] << ", "
        << lim.upper[j] << "]";
      if (lim.position_margin > 0.0) s << " less the margin " << lim.position_margin << " rad";
      return Check::fail(Check::kInvalidGoal, s.str());
    }
    if (!msg.velocities.empty()) {
      const double v = msg.velocities[j];
      if (!finite(v))
        return Check::fail(Check::kInvalidGoal, "velocities of joint '" + arm_joints[j] + "': not finite");
      if (std::abs(v) > lim.max_velocity[j]) {
        std::ostringstream s;
        s << "velocities of joint '" << arm_joints[j] << "': |" << v << "| rad/s exceeds the velocity limit "
          << lim.max_velocity[j] << " rad/s";
        return Check::fail(Check::kInvalidGoal, s.str());
      }
    }
  }
  for (std::size_t j = 0; j < n; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    out.positions[jj] = msg.positions[j];
    out.velocities[jj] = msg.velocities.empty() ? 0.0 : msg.velocities[j];
  }
  out.has_velocities = !msg.velocities.empty();
  out.time_from_start = tfs;
  return {};
}

Check toBasePose(const geometry_msgs::PoseStamped& msg, const std::string& base_frame, const std::string& root_frame,
                 const Eigen::Isometry3d& base_in_root, Eigen::Isometry3d& out) {
  const auto& p = msg.pose.position;
  const auto& o = msg.pose.orientation;
  if (!finite(p.x) || !finite(p.y) || !finite(p.z))
    return Check::fail(Check::kInvalidGoal, "pose.position: not finite");
  if (!finite(o.x) || !finite(o.y) || !finite(o.z) || !finite(o.w))
    return Check::fail(Check::kInvalidGoal, "pose.orientation: not finite");
  Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > 1e-3) {
    std::ostringstream s;
    s << "pose.orientation: quaternion norm " << norm << ", expected 1";
    return Check::fail(Check::kInvalidGoal, s.str());
  }
  q.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p.x, p.y, p.z);
  const std::string& f = msg.header.frame_id;
  const std::string frame = (!f.empty() && f[0] == '/') ? f.substr(1) : f;
  if (frame.empty() || frame == base_frame) {
    out = pose;
  } else if (frame == root_frame) {
    out = base_in_root.inverse() * pose;
  } else {
    return Check::fail(Check::kInvalidGoal, "header.frame_id '" + f + "': expected the arm's base frame '" +
                                                base_frame + "' or the robot's root frame '" + root_frame +
                                                "' (the node does not look up tf)");
  }
  return {};
}

}  // namespace compliant::ros_bridge
