// URDF text from a plain model (urdf.hpp); the reader is robot_urdf.cpp.
#include <reuleaux/kinematics/parsers/urdf.hpp>

#include <cmath>
#include <sstream>

namespace reuleaux::parsers {

std::string urdf_xml(const UrdfModel& model) {
  auto xyz = [](const Eigen::Vector3d& v) {
    std::ostringstream t;
    t.precision(12);
    t << v.x() << " " << v.y() << " " << v.z();
    return t.str();
  };
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n";
  if (!model.comment.empty()) o << "<!-- " << model.comment << " -->\n";
  o << "<robot name=\"" << model.name << "\">\n";
  for (const UrdfLink& l : model.links) {
    if (l.mesh.empty()) {
      o << "  <link name=\"" << l.name << "\"/>\n";
      continue;
    }
    o << "  <link name=\"" << l.name << "\">\n    <visual>\n      <origin xyz=\"" << xyz(l.mesh_origin) << "\" rpy=\"0 0 0\"/>\n"
      << "      <geometry><mesh filename=\"" << l.mesh << "\"/></geometry>\n    </visual>\n  </link>\n";
  }
  for (const UrdfJoint& j : model.joints) {
    if (!j.comment.empty()) o << "  <!-- " << j.comment << " -->\n";
    o << "  <joint name=\"" << j.name << "\" type=\"" << j.type << "\">\n    <parent link=\"" << j.parent << "\"/>\n    <child link=\"" << j.child
      << "\"/>\n    <origin xyz=\"" << xyz(j.origin) << "\" rpy=\"0 0 0\"/>\n";
    if (j.type != "fixed") o << "    <axis xyz=\"" << xyz(j.axis.normalized()) << "\"/>\n";
    if (j.limits) {
      // URDF has no infinite limit; 10⁶ stands for one.
      auto end = [](double x) { return std::to_string(std::isfinite(x) ? x : std::copysign(1e6, x)); };
      o << "    <limit lower=\"" << end(j.limits->first) << "\" upper=\"" << end(j.limits->second) << "\" effort=\"0\" velocity=\"0\"/>\n";
    }
    o << "  </joint>\n";
  }
  o << "</robot>\n";
  return o.str();
}

}  // namespace reuleaux::parsers
