// The one reader and the file fields of the result objects of schema reuleaux/analysis-1: what
// batch's summary and CSV, the store's row and the HTML index take from a result, read in one
// place. nlohmann-json and the standard library only (the store links it without the engine).
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace reuleaux::report {

inline constexpr const char* kAnalysisSchema = "reuleaux/analysis-1";

/// One line of JSON that never throws on bytes: strings that are not valid UTF-8 (file names from
/// other systems, quoted file content) have their bad bytes replaced by U+FFFD.
std::string json_line(const nlohmann::json& j);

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

/// The summary fields of a result object; absent fields stay empty. Reads any object, a failure's
/// or a malformed one's, without throwing.
struct AnalysisSummary {
  std::string file;  ///< the `file` field as written (UTF-8, perhaps with U+FFFD)
  std::string path;  ///< file_of: the exact bytes
  bool ok = false;
  std::string schema;
  std::string error;
  std::string pair_class;  ///< `symmetry.class`: a lower pair, "none", or "" for a failure
  std::optional<int> dof;
  std::optional<bool> grippable;
  std::optional<double> margin, pitch, radius;
  std::optional<std::array<double, 3>> axis_point, axis_direction;
};
AnalysisSummary summary_of(const nlohmann::json& result);

}  // namespace reuleaux::report
