// `reuleaux grasp`.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace reuleaux::cli {

struct GraspCommandOptions {
  std::string file;
  int fingers = 7, candidates = 2000;
  double min_distance = 0;
  bool json = false;
};

void add_grasp(CLI::App& app, GraspCommandOptions& o);
int run_grasp(const GraspCommandOptions& o);

}  // namespace reuleaux::cli
