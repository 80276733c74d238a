// Stage 6 of the pipeline, the report: the JSON object of schema reuleaux/analysis-1 and the
// readable text of `reuleaux analyze`.
#pragma once

#include <reuleaux/io/part.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace reuleaux::cli {

struct Timing {
  double load = 0, normals = 0, analysis = 0;
};

/// One file's result: the part and its analysis, or the error that stopped it.
struct Result {
  std::string file;  ///< as given
  std::optional<io::Part> part;
  std::optional<Analysis> analysis;
  std::string error;  ///< empty when ok
  double tolerance = 0;
  Timing timing;
  bool ok() const { return error.empty(); }
};

/// Loads and analyses one file; never throws (errors land in Result::error).
Result run_file(const std::string& file, const io::PartOptions& part_options, const AnalysisOptions& options);

nlohmann::json to_json(const Result& r);
std::string to_text(const Result& r);

}  // namespace reuleaux::cli
