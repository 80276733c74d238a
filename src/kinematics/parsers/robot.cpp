#include <reuleaux/kinematics/parsers/robot.hpp>

#include <filesystem>

namespace reuleaux::parsers {

Chain read_robot(const std::string& path, const std::string& base, const std::string& tip) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".json") return read_chain_json(path);
  if (ext == ".urdf" || ext == ".xml") return read_urdf(path, base, tip);
  throw io::LoadError(path, "unknown robot format '" + ext + "' (use .urdf or .json)");
}

}  // namespace reuleaux::parsers
