// The urdfdom adapter: a URDF kinematic tree → the product-of-exponentials chain base → tip.
#include <reuleaux/kinematics/parsers/urdf.hpp>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <filesystem>

namespace reuleaux::parsers {

using io::LoadError;
namespace {

/// urdfdom reports through console_bridge, straight to the terminal ("Error: … at line 461 in
/// ./urdf_parser/src/joint.cpp"). While it parses, its messages are kept instead, and the first
/// error is said in the LoadError, in the program's own words.
class KeptMessages : public console_bridge::OutputHandler {
 public:
  KeptMessages() { console_bridge::useOutputHandler(this); }
  ~KeptMessages() override { console_bridge::restorePreviousOutputHandler(); }
  KeptMessages(const KeptMessages&) = delete;
  KeptMessages& operator=(const KeptMessages&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

SE3<double> pose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  const Eigen::Quaterniond q(w, x, y, z);
  return SE3<double>(Matrix3<double>(q.normalized().toRotationMatrix()), Eigen::Vector3d(p.position.x, p.position.y, p.position.z));
}

}  // namespace

Chain read_urdf(const std::string& path, const std::string& base, const std::string& tip) {
  if (!std::filesystem::exists(path)) throw LoadError(path, "no such file");
  urdf::ModelInterfaceSharedPtr model;
  std::string why;
  {
    KeptMessages messages;
    model = urdf::parseURDFFile(path);
    why = messages.first_error;
  }
  if (!model) throw LoadError(path, "not a valid URDF (urdfdom: " + (why.empty() ? std::string("it could not parse the file") : why) + ")");
  const auto root = model->getRoot();
  if (!root) throw LoadError(path, "the URDF has no root link");
  const std::string base_name = base.empty() ? root->name : base;
  std::string tip_name = tip;
  if (tip_name.empty()) {
    std::vector<std::string> leaves;
    for (const auto& [name, link] : model->links_)
      if (link->child_links.empty()) leaves.push_back(name);
    if (leaves.size() != 1) throw LoadError(path, "the URDF has " + std::to_string(leaves.size()) + " leaf links: name the tip (option tip)");
    tip_name = leaves[0];
  }
  if (!model->getLink(base_name)) throw LoadError(path, "no link named '" + base_name + "'");
  if (!model->getLink(tip_name)) throw LoadError(path, "no link named '" + tip_name + "'");
  // Walk up from the tip to the base.
  std::vector<urdf::JointConstSharedPtr> path_joints;
  for (auto link = model->getLink(tip_name); link->name != base_name;) {
    const auto joint = link->parent_joint;
    if (!joint) throw LoadError(path, "link '" + base_name + "' is not an ancestor of '" + tip_name + "'");
    path_joints.push_back(joint);
    link = model->getLink(joint->parent_link_name);
  }
  Chain chain;
  SE3<double> T;  // the current link's frame in the base frame at zero
  for (auto it = path_joints.rbegin(); it != path_joints.rend(); ++it) {
    const urdf::Joint& j = **it;
    T = T * pose(j.parent_to_joint_origin_transform);
    const Eigen::Vector3d axis = T.R * Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
    switch (j.type) {
      case urdf::Joint::FIXED: break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        Joint r = Joint::revolute(j.name, axis, T.t);
        r.continuous = j.type == urdf::Joint::CONTINUOUS;
        if (!r.continuous && j.limits) r.lower = j.limits->lower, r.upper = j.limits->upper;
        chain.joints.push_back(r);
        break;
      }
      case urdf::Joint::PRISMATIC: {
        Joint p = Joint::prismatic(j.name, axis);
        if (j.limits) p.lower = j.limits->lower, p.upper = j.limits->upper;
        chain.joints.push_back(p);
        break;
      }
      default: throw LoadError(path, "joint '" + j.name + "' is floating or planar; only serial 1-dof joints are supported");
    }
  }
  chain.home = T;
  return chain;
}

}  // namespace reuleaux::parsers
