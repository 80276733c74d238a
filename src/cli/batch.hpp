#pragma once

#include <reuleaux/pipeline/pipeline.hpp>

#include <nlohmann/json.hpp>

#include "workers.hpp"

#include <string>
#include <vector>

namespace reuleaux::cli {

struct BatchOptions {
  std::vector<std::string> paths;
  std::string out;                 ///< JSON lines, appended per file as it finishes
  std::string csv;                 ///< summary CSV, written at the end
  std::string labels;              ///< ground truth to compare with (meshes/labels.json format)
  std::string html;                ///< index page; each part's page is written beside it
  std::string patch_labels;        ///< folder: each file's patch labels (<name>.labels.txt), with --patches implied
  std::string db;                  ///< results store (SQLite file or postgresql:// address); resumes by content
  unsigned shard = 0, shards = 1;  ///< --shard I/N: only the files of shard I of N
  int jobs = 0;
  bool resume = false;
  bool retry_failed = false;  ///< with resume: analyse again the files whose earlier line failed
  WorkerLimits limits;
  bool quiet = false;
};

/// Exit status: 0 all succeeded, 1 some failed; label disagreements are reported, not counted.
int run_batch(const BatchOptions& batch, const pipeline::PipelineOptions& options);

/// The CSV summary (`batch --csv`, `query --csv`): the header line, and one line per result
/// object (schema reuleaux/analysis-1), each ending in a newline.
std::string csv_header();
std::string csv_line(const nlohmann::json& result);

/// Compares a result object (schema reuleaux/analysis-1) with one label; empty when they agree,
/// else what differs.
std::string compare_with_label(const nlohmann::json& result, const nlohmann::json& label);

}  // namespace reuleaux::cli
