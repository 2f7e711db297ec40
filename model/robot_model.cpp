#include "compliant/model/robot_model.hpp"

#include <urdf_parser/urdf_parser.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <fstream>
#include <limits>
#include <sstream>

namespace compliant {
namespace {

// Rigid-body inertia of the subtree rooted at `element`, in that element's link frame, with every joint in
// it at zero: what a gripper or sensor hanging off the chain weighs, as seen by the chain.
KDL::RigidBodyInertia subtreeInertia(const KDL::SegmentMap::const_iterator& element) {
  KDL::RigidBodyInertia inertia = element->second.segment.getInertia();
  for (const auto& child : element->second.children) {
    inertia = inertia + child->second.segment.pose(0.0) * subtreeInertia(child);
  }
  return inertia;
}

// Copies the chain, adding to each segment the inertia of the branches that leave it but are not part of
// the chain (gripper links, tool frames beside the tip), so that gravity compensation carries them.
KDL::Chain lumpSideBranches(const KDL::Tree& tree, const KDL::Chain& chain) {
  KDL::Chain lumped;
  for (std::size_t s = 0; s < chain.segments.size(); ++s) {
    const KDL::Segment& segment = chain.segments[s];
    const std::string next = s + 1 < chain.segments.size() ? chain.segments[s + 1].getName() : "";
    KDL::RigidBodyInertia inertia = segment.getInertia();
    const auto element = tree.getSegment(segment.getName());
    for (const auto& child : element->second.children) {
      const KDL::Segment& child_segment = child->second.segment;
      if (child_segment.getName() == next) continue;
      inertia = inertia + child_segment.pose(0.0) * subtreeInertia(child);
    }
    lumped.addSegment(KDL::Segment(segment.getName(), segment.getJoint(), segment.getFrameToTip(), inertia));
  }
  return lumped;
}

std::string joinNames(const std::map<std::string, urdf::LinkSharedPtr>& links) {
  std::string out;
  for (const auto& [name, link] : links) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

RobotModel RobotModel::fromUrdfString(const std::string& urdf_xml, const std::string& base_link,
                                      const std::string& tip_link) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_xml);
  if (!urdf) throw ModelError("URDF could not be parsed (malformed XML or invalid robot description)");
  for (const std::string* link : {&base_link, &tip_link}) {
    if (!urdf->getLink(*link)) {
      throw ModelError("URDF '" + urdf->getName() + "' has no link '" + *link +
                       "'; links are: " + joinNames(urdf->links_));
    }
  }
  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(*urdf, tree)) {
    throw ModelError("URDF '" + urdf->getName() + "' could not be converted to a KDL tree");
  }
  KDL::Chain path;
  if (!tree.getChain(base_link, tip_link, path)) {
    throw ModelError("no kinematic chain from '" + base_link + "' to '" + tip_link + "'");
  }
  if (path.getNrOfJoints() == 0) {
    throw ModelError("the chain from '" + base_link + "' to '" + tip_link + "' has no movable joint");
  }
  auto chain = std::make_shared<const KDL::Chain>(lumpSideBranches(tree, path));

  RobotModel model;
  const std::string root = tree.getRootSegment()->first;
  if (root != base_link) {
    KDL::Chain to_base;
    if (tree.getChain(root, base_link, to_base)) {
      KDL::ChainFkSolverPos_recursive fk(to_base);
      KDL::JntArray zero(to_base.getNrOfJoints());
      KDL::Frame frame;
      fk.JntToCart(zero, frame);
      model.base_in_root_.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(frame.M.data);
      model.base_in_root_.translation() = Eigen::Vector3d(frame.p.x(), frame.p.y(), frame.p.z());
      model.gravity_ = model.base_in_root_.linear().transpose() * Eigen::Vector3d(0.0, 0.0, -9.81);
    }
  }
  model.chain_ = chain;
  model.base_link_ = base_link;
  model.tip_link_ = tip_link;
  const std::size_t n = chain->getNrOfJoints();
  model.lower_.resize(n);
  model.upper_.resize(n);
  model.velocity_.resize(n);
  model.effort_.resize(n);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const KDL::Segment& segment : chain->segments) {
    const KDL::Joint& kdl_joint = segment.getJoint();
    if (kdl_joint.getType() == KDL::Joint::None) continue;
    const urdf::JointConstSharedPtr joint = urdf->getJoint(kdl_joint.getName());
    const std::size_t i = model.joint_names_.size();
    model.joint_names_.push_back(joint->name);
    switch (joint->type) {
      case urdf::Joint::CONTINUOUS: model.joint_kinds_.push_back(JointKind::kContinuous); break;
      case urdf::Joint::PRISMATIC: model.joint_kinds_.push_back(JointKind::kPrismatic); break;
      case urdf::Joint::REVOLUTE: model.joint_kinds_.push_back(JointKind::kRevolute); break;
      default:
        throw ModelError("joint '" + joint->name +
                         "' has a type this library does not support "
                         "(expected revolute, continuous or prismatic)");
    }
    const bool continuous = joint->type == urdf::Joint::CONTINUOUS;
    const bool has_limits = joint->limits != nullptr;
    model.lower_[i] = (continuous || !has_limits) ? -kInf : joint->limits->lower;
    model.upper_[i] = (continuous || !has_limits) ? kInf : joint->limits->upper;
    model.velocity_[i] = (has_limits && joint->limits->velocity > 0) ? joint->limits->velocity : kInf;
    model.effort_[i] = (has_limits && joint->limits->effort > 0) ? joint->limits->effort : kInf;
    if (!continuous && has_limits && model.lower_[i] > model.upper_[i]) {
      std::ostringstream msg;
      msg << "joint '" << joint->name << "': lower limit " << model.lower_[i] << " exceeds upper limit "
          << model.upper_[i];
      throw ModelError(msg.str());
    }
  }
  return model;
}

RobotModel RobotModel::fromUrdfFile(const std::string& path, const std::string& base_link,
                                    const std::string& tip_link) {
  std::ifstream file(path);
  if (!file) throw ModelError("cannot open URDF file '" + path + "'");
  std::stringstream xml;
  xml << file.rdbuf();
  try {
    return fromUrdfString(xml.str(), base_link, tip_link);
  } catch (const ModelError& e) {
    throw ModelError(path + ": " + e.what());
  }
}

double RobotModel::movingMass() const {
  double mass = 0.0;
  for (const KDL::Segment& segment : chain_->segments) mass += segment.getInertia().getMass();
  return mass;
}

}  // namespace compliant
