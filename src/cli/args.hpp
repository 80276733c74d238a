// Parsing command-line values beyond what CLI11 checks.
#pragma once

#include <reuleaux/pipeline/pipeline.hpp>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace reuleaux::cli {

/// A library message with every "option <field>" (the options struct's field it names, as in
/// "over the limit (option max_elements)") said as the program's flag ("--max-elements").
std::string with_flags(std::string message);

/// "1, 2.5,3" → {1, 2.5, 3}; throws std::invalid_argument naming `what` on a bad item.
std::vector<double> numbers(const std::string& s, const std::string& what);

/// The pipeline's options as flags of `app` (analyze, batch, grasp, visibility), bound to their one
/// owner; `patches`: with --patches and --min-patch-area.
void add_pipeline_options(CLI::App* app, pipeline::PipelineOptions& o, bool patches = true);
void add_patch_options(CLI::App* app, pipeline::PipelineOptions& o);
/// --deflection and --unit (STEP and IGES, and any file's unit).
void add_cad_options(CLI::App* app, pipeline::PartOptions& o);
/// --max-deviation, and with `optional` --no-group (the group is searched unless asked not to).
void add_group_options(CLI::App* app, pipeline::PipelineOptions& o, bool optional);

}  // namespace reuleaux::cli
