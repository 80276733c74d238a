// Small pieces of every report: JSON of vectors and twists, readable vectors, lower-pair
// parameters under the schema's names, JSON that never throws on bytes, and file identities.
#pragma once

#include <reuleaux/lie/se3.hpp>
#include <reuleaux/symmetry/classify.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace reuleaux::report {

nlohmann::json vec(const Eigen::Vector3d& v);
nlohmann::json vec6(const Twist<double>& s);  ///< (ω, v)

/// The parameters of a lower pair under the names of schema reuleaux/analysis-1, which
/// meshes/labels.json shares: for a Symmetry found and for a shapes::Truth, which name them alike.
template <class Parameters>
void put_pair_parameters(nlohmann::json& j, LowerPair pair, const Parameters& s) {
  switch (pair) {
    case LowerPair::revolute:
    case LowerPair::helical:
    case LowerPair::cylindrical:
      j["axis"] = {{"point", vec(s.axis_point)}, {"direction", vec(s.axis_direction)}};
      if (pair == LowerPair::helical) j["pitch"] = s.pitch;
      if (pair == LowerPair::cylindrical) j["radius"] = s.radius;
      break;
    case LowerPair::prismatic: j["direction"] = vec(s.direction); break;
    case LowerPair::spherical: j["center"] = vec(s.center), j["radius"] = s.radius; break;
    case LowerPair::planar: j["normal"] = vec(s.normal), j["point"] = vec(s.point); break;
    default: break;
  }
}

/// One line of JSON that never throws on bytes: strings that are not valid UTF-8 (file names from
/// other systems, quoted file content) have their bad bytes replaced by U+FFFD.
std::string json_line(const nlohmann::json& j);

bool valid_utf8(std::string_view s);
/// The bytes of s with '%', controls and every byte ≥ 0x80 as %XX, so that a non-UTF-8 file name
/// survives JSON exactly (the `file_bytes` field); `percent_decoded` inverts it.
std::string percent_encoded(std::string_view s);
std::string percent_decoded(std::string_view s);

/// Size and modification time (Unix seconds, UTC) of a file, for results and --resume.
struct FileIdentity {
  std::uintmax_t size = 0;
  std::int64_t mtime = 0;
  bool ok = false;  ///< false when the file cannot be stat'ed
};
FileIdentity file_identity(const std::string& path);

/// A result object's file fields for a path: `file`, `file_bytes` (exactly when the name is not
/// UTF-8; removed when it is) and, when `id.ok`, `file_size` and `file_mtime`.
void set_file_fields(nlohmann::json& result, const std::string& path, const FileIdentity& id);
/// The path a result object names: its exact bytes (`file_bytes`) when the name is not UTF-8.
std::string file_of(const nlohmann::json& result);

}  // namespace reuleaux::report
