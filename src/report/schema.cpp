#include <reuleaux/report/schema.hpp>
#include <reuleaux/util/text.hpp>

#include <sys/stat.h>

namespace reuleaux::report {

using util::percent_decoded;
using util::percent_encoded;
using util::valid_utf8;

std::string json_line(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

FileIdentity file_identity(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return {std::uintmax_t(st.st_size), std::int64_t(st.st_mtime), true};
}

void set_file_fields(nlohmann::json& j, const std::string& path, const FileIdentity& id) {
  j["file"] = path;
  if (valid_utf8(path))
    j.erase("file_bytes");
  else
    j["file_bytes"] = percent_encoded(path);
  if (id.ok) {
    j["file_size"] = id.size;
    j["file_mtime"] = id.mtime;  // Unix seconds, UTC
  }
}

std::string file_of(const nlohmann::json& j) {
  return j.contains("file_bytes") ? percent_decoded(j["file_bytes"].get<std::string>()) : j.value("file", std::string());
}

namespace {

// Typed reads that give nothing, never an exception, for a field that is absent or of another type.
std::optional<double> number_in(const nlohmann::json& j, const char* key) {
  if (j.is_object() && j.contains(key) && j[key].is_number()) return j[key].get<double>();
  return std::nullopt;
}
std::string string_in(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}
std::optional<bool> bool_in(const nlohmann::json& j, const char* key) {
  if (j.is_object() && j.contains(key) && j[key].is_boolean()) return j[key].get<bool>();
  return std::nullopt;
}
std::optional<std::array<double, 3>> vector_in(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) return std::nullopt;
  const nlohmann::json& v = j[key];
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) return std::nullopt;
  return std::array<double, 3>{v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

}  // namespace

AnalysisSummary summary_of(const nlohmann::json& j) {
  AnalysisSummary s;
  s.file = string_in(j, "file");
  s.path = j.is_object() && j.contains("file_bytes") && j["file_bytes"].is_string() ? file_of(j) : s.file;
  s.ok = bool_in(j, "ok").value_or(false);
  s.schema = string_in(j, "schema");
  s.error = string_in(j, "error");
  s.grippable = bool_in(j, "grippable");
  if (!j.is_object() || !j.contains("symmetry") || !j["symmetry"].is_object()) return s;
  const nlohmann::json& y = j["symmetry"];
  s.pair_class = string_in(y, "class");
  if (y.contains("dof") && y["dof"].is_number_integer()) s.dof = y["dof"].get<int>();
  s.margin = number_in(y, "margin"), s.pitch = number_in(y, "pitch"), s.radius = number_in(y, "radius");
  if (y.contains("axis") && y["axis"].is_object()) {
    s.axis_point = vector_in(y["axis"], "point"), s.axis_direction = vector_in(y["axis"], "direction");
    if (!s.axis_point || !s.axis_direction) s.axis_point.reset(), s.axis_direction.reset();
  }
  return s;
}

}  // namespace reuleaux::report
