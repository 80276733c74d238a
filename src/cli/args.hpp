// Parsing command-line values beyond what CLI11 checks.
#pragma once

#include <reuleaux/io/pipeline.hpp>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace reuleaux::cli {

/// "1, 2.5,3" → {1, 2.5, 3}; throws std::invalid_argument naming `what` on a bad item.
std::vector<double> numbers(const std::string& s, const std::string& what);

/// The pipeline's options as flags of `app` (analyze, batch, grasp, visibility), bound to their one
/// owner; `patches`: with --patches and --min-patch-area.
void add_pipeline_options(CLI::App* app, io::PipelineOptions& o, bool patches = true);
void add_patch_options(CLI::App* app, io::PipelineOptions& o);

}  // namespace reuleaux::cli
