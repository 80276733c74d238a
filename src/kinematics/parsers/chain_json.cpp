// The JSON chain, read and written (chain_json.hpp).
#include <reuleaux/kinematics/parsers/chain_json.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace reuleaux::parsers {

using io::LoadError;

Chain read_chain_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LoadError(path, "cannot open the file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw LoadError(path, std::string("not valid JSON (") + e.what() + ")");
  }
  auto vec = [&](const nlohmann::json& a, const std::string& what) {
    if (!a.is_array() || a.size() != 3) throw LoadError(path, what + " must be an array of 3 numbers");
    return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
  };
  Chain chain;
  try {
    if (!j.contains("joints") || !j["joints"].is_array()) throw LoadError(path, "no \"joints\" array");
    for (const auto& jj : j["joints"]) {
      const std::string name = jj.value("name", "joint" + std::to_string(chain.dof() + 1));
      const std::string type = jj.value("type", "");
      const Eigen::Vector3d axis = vec(jj.value("axis", nlohmann::json()), name + ": \"axis\"");
      if (!(axis.norm() > 0)) throw LoadError(path, name + ": zero axis");
      const Eigen::Vector3d point = jj.contains("point") ? vec(jj["point"], name + ": \"point\"") : Eigen::Vector3d::Zero();
      Joint joint;
      if (type == "revolute" || type == "continuous")
        joint = Joint::revolute(name, axis, point), joint.continuous = type == "continuous";
      else if (type == "prismatic")
        joint = Joint::prismatic(name, axis);
      else if (type == "helical")
        joint = Joint::helical(name, axis, point, jj.at("pitch").get<double>());
      else
        throw LoadError(path, name + ": unknown joint type '" + type + "' (revolute, continuous, prismatic, helical)");
      if (jj.contains("lower")) joint.lower = jj["lower"].get<double>();
      if (jj.contains("upper")) joint.upper = jj["upper"].get<double>();
      chain.joints.push_back(joint);
    }
    if (j.contains("tool")) {
      const auto& t = j["tool"];
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      if (t.contains("quaternion")) {
        const auto& a = t["quaternion"];
        q = Eigen::Quaterniond(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>(), a.at(3).get<double>()).normalized();
      }
      chain.home =
          SE3<double>(Matrix3<double>(q.toRotationMatrix()), t.contains("position") ? vec(t["position"], "tool position") : Eigen::Vector3d::Zero());
    }
  } catch (const nlohmann::json::exception& e) {
    throw LoadError(path, std::string("malformed chain (") + e.what() + ")");
  }
  return chain;
}

std::string chain_json(const Chain& chain, const std::string& about) {
  using Vec3 = Eigen::Vector3d;
  std::ostringstream o;
  o.precision(12);
  auto v3 = [&](const Vec3& v) {
    std::ostringstream t;
    t.precision(12);
    t << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
    return t.str();
  };
  o << "{\n  \"_about\": \"" << about << "\",\n  \"joints\": [\n";
  for (std::size_t k = 0; k < chain.joints.size(); ++k) {
    const Joint& j = chain.joints[k];
    const Vec3 w = j.screw.omega(), v = j.screw.v();
    o << "    {\"name\": \"" << j.name << "\", ";
    if (j.type == JointType::prismatic) {
      o << "\"type\": \"prismatic\", \"axis\": " << v3(v.normalized());
    } else {
      const Vec3 d = w.normalized(), point = d.cross(v);  // the axis point nearest the origin
      const double h = d.dot(v);                          // pitch / 2π
      o << "\"type\": \""
        << (j.type == JointType::helical ? "helical"
            : j.continuous               ? "continuous"
                                         : "revolute")
        << "\", \"axis\": " << v3(d) << ", \"point\": " << v3(point);
      if (j.type == JointType::helical) o << ", \"pitch\": " << 2 * M_PI * h;
    }
    if (std::isfinite(j.lower)) o << ", \"lower\": " << j.lower;
    if (std::isfinite(j.upper)) o << ", \"upper\": " << j.upper;
    o << "}" << (k + 1 < chain.joints.size() ? "," : "") << "\n";
  }
  const Eigen::Quaterniond q(chain.home.R);
  o << "  ],\n  \"tool\": {\"position\": " << v3(chain.home.t) << ", \"quaternion\": [" << q.w() << ", " << q.x() << ", " << q.y() << ", " << q.z()
    << "]}\n}\n";
  return o.str();
}

}  // namespace reuleaux::parsers
