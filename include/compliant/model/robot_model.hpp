// RobotModel: the immutable kinematic/dynamic description of one serial chain (base link -> tip link)
// taken from a URDF. Built once, off the real-time path; the hot computations live in KinematicsData
// (kinematics.hpp), sized from the model at construction, in the style of Pinocchio's Model/Data.
#pragma once

#include "compliant/core/error.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace KDL {
class Chain;
}

namespace compliant {

// Thrown for every set-up problem with a robot description: malformed URDF, missing link, no movable joint.
class ModelError : public Error {
 public:
  using Error::Error;
};

enum class JointKind { kRevolute, kContinuous, kPrismatic };

class RobotModel {
 public:
  // Parses `urdf_xml` and extracts the chain from `base_link` to `tip_link`. Only the joints on that path
  // count: other branches of the tree (grippers, a second arm) are ignored. Throws ModelError.
  static RobotModel fromUrdfString(const std::string& urdf_xml, const std::string& base_link,
                                   const std::string& tip_link);
  static RobotModel fromUrdfFile(const std::string& path, const std::string& base_link, const std::string& tip_link);

  std::size_t dof() const { return joint_names_.size(); }
  const std::string& baseLink() const { return base_link_; }
  const std::string& tipLink() const { return tip_link_; }
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const std::vector<JointKind>& jointKinds() const { return joint_kinds_; }
  bool isContinuous(std::size_t i) const { return joint_kinds_[i] == JointKind::kContinuous; }

  // Position limits [rad or m] (±inf for continuous joints), velocity [rad/s or m/s], effort [N·m or N].
  const Eigen::VectorXd& lowerLimits() const { return lower_; }
  const Eigen::VectorXd& upperLimits() const { return upper_; }
  const Eigen::VectorXd& velocityLimits() const { return velocity_; }
  const Eigen::VectorXd& effortLimits() const { return effort_; }

  // Gravity acceleration in the base frame [m/s²]: (0, 0, −9.81) in the URDF's root frame, rotated into
  // the base link (an arm mounted sideways, like Frank's, sees gravity along its base y axis). Movable
  // joints between the root and the base (a lift) are taken at zero.
  const Eigen::Vector3d& gravity() const { return gravity_; }
  void setGravity(const Eigen::Vector3d& g) { gravity_ = g; }

  // Total mass of the links that move with the chain (everything after the base link) [kg].
  double movingMass() const;

  // Pose of the base link in the URDF root link's frame (same convention as the gravity above).
  const Eigen::Isometry3d& basePoseInRoot() const { return base_in_root_; }

  const KDL::Chain& chain() const { return *chain_; }

 private:
  RobotModel() = default;

  std::shared_ptr<const KDL::Chain> chain_;  // shared so that copies keep solver references valid
  std::string base_link_, tip_link_;
  std::vector<std::string> joint_names_;
  std::vector<JointKind> joint_kinds_;
  Eigen::VectorXd lower_, upper_, velocity_, effort_;
  Eigen::Vector3d gravity_{0.0, 0.0, -9.81};
  Eigen::Isometry3d base_in_root_ = Eigen::Isometry3d::Identity();
};

}  // namespace compliant
