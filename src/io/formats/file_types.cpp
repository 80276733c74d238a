#include <reuleaux/io/file_types.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace reuleaux::io {

const std::vector<FileType>& file_types() {
  static const std::vector<FileType> table = {
      {"stl", Reader::stl, true, false},   {"obj", Reader::obj, true, false},    {"ply", Reader::ply, true, true},
      {"off", Reader::off, true, false},   {"gltf", Reader::scene, true, false}, {"glb", Reader::scene, true, false},
      {"3mf", Reader::scene, true, false}, {"dae", Reader::scene, true, false},  {"fbx", Reader::scene, true, false},
      {"3ds", Reader::scene, true, false}, {"amf", Reader::scene, true, false},  {"pcd", Reader::pcd, false, true},
      {"xyz", Reader::text, false, true},  {"pwn", Reader::text, false, true},   {"txt", Reader::text, false, true},
      {"step", Reader::cad, true, false},  {"stp", Reader::cad, true, false},    {"iges", Reader::cad, true, false},
      {"igs", Reader::cad, true, false}};
  return table;
}

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty()) ext = ext.substr(1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

const FileType* file_type(const std::string& path) {
  const std::string ext = extension_of(path);
  for (const FileType& t : file_types())
    if (ext == t.extension) return &t;
  return nullptr;
}

RawGeometry read_bytes_as(Reader reader, std::string_view bytes, const LoadLimits& limits) {
  switch (reader) {
    case Reader::stl: return read_stl(bytes, limits);
    case Reader::ply: return read_ply(bytes, limits);
    case Reader::off: return read_off(bytes, limits);
    case Reader::obj: return read_obj(bytes, limits);
    case Reader::pcd: return read_pcd(bytes, limits);
    case Reader::text: return read_text_points(bytes, limits);
    case Reader::scene:
    case Reader::cad: break;
  }
  throw std::invalid_argument("read_bytes_as: scene and CAD files are read by read_mesh (assimp) and read_cad (OpenCASCADE), not from bytes");
}

}  // namespace reuleaux::io
