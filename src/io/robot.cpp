#include <reuleaux/io/robot.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace reuleaux::io {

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
      if (type == "revolute" || type == "continuous") joint = Joint::revolute(name, axis, point), joint.continuous = type == "continuous";
      else if (type == "prismatic") joint = Joint::prismatic(name, axis);
      else if (type == "helical") joint = Joint::helical(name, axis, point, jj.at("pitch").get<double>());
      else throw LoadError(path, name + ": unknown joint type '" + type + "' (revolute, continuous, prismatic, helical)");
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
      chain.home = SE3<double>(Matrix3<double>(q.toRotationMatrix()),
                               t.contains("position") ? vec(t["position"], "tool position") : Eigen::Vector3d::Zero());
    }
  } catch (const nlohmann::json::exception& e) {
    throw LoadError(path, std::string("malformed chain (") + e.what() + ")");
  }
  return chain;
}

Chain read_robot(const std::string& path, const std::string& base, const std::string& tip) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".json") return read_chain_json(path);
  if (ext == ".urdf" || ext == ".xml") return read_urdf(path, base, tip);
  throw LoadError(path, "unknown robot format '" + ext + "' (use .urdf or .json)");
}

}  // namespace reuleaux::io
