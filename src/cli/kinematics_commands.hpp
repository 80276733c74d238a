// `reuleaux fk` and `reuleaux ik`.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace reuleaux::cli {

struct RobotOptions {
  std::string robot, base, tip, q, pose, position, weights, seed, method = "newton";
  bool json = false;
  double max_residual = 1e-5, timeout_ms = 50, seed_weight = 0;
};

void add_fk(CLI::App& app, RobotOptions& o);
void add_ik(CLI::App& app, RobotOptions& o);
int run_fk(const RobotOptions& o);
int run_ik(const RobotOptions& o);

}  // namespace reuleaux::cli
