// The grasp of a part as `reuleaux grasp` and the Python package report it: the JSON object and
// the text of pipeline::grasp_part's result.
#pragma once

#include <reuleaux/pipeline/grasp_part.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace reuleaux::report {

struct GraspOutcome {
  bool found = false;
  nlohmann::json json;  ///< as `reuleaux grasp --json` prints it
  std::string text;     ///< as `reuleaux grasp` prints it
};

/// The grasp of an analysed part in words: `run` is pipeline::grasp_part(r, request).
GraspOutcome grasp_report(const pipeline::Result& r, const pipeline::GraspRequest& request, const pipeline::GraspRun& run);

}  // namespace reuleaux::report
