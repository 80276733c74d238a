// reuleaux symmetries: a part's symmetry group up to details; reuleaux bop: BOP's models_info.json
// for a folder of models.
#pragma once

#include <reuleaux/pipeline/pipeline.hpp>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace reuleaux::cli {

struct SymmetriesCommandOptions {
  std::vector<std::string> files;
  bool json = false;
  std::string html;
  pipeline::PipelineOptions pipeline;
};

struct BopCommandOptions {
  std::string models;
  std::string out;
  bool quiet = false;
  pipeline::PipelineOptions pipeline;
};

void add_symmetries(CLI::App& app, SymmetriesCommandOptions& o);
int run_symmetries(const SymmetriesCommandOptions& o);
void add_bop(CLI::App& app, BopCommandOptions& o);
int run_bop(const BopCommandOptions& o);

}  // namespace reuleaux::cli
