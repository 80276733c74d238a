// Stage 6 of the pipeline, the report: the JSON object of schema reuleaux/analysis-1 and the
// readable text of `reuleaux analyze`, from a pipeline result.
#pragma once

#include <reuleaux/io/pipeline.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace reuleaux::report {

/// The result as one JSON object (schema reuleaux/analysis-1); `options` are those it ran with.
nlohmann::json to_json(const io::Result& r, const io::PipelineOptions& options);
std::string to_text(const io::Result& r);

}  // namespace reuleaux::report
