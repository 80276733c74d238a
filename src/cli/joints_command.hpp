// reuleaux joints: the lower pairs between touching parts, and the chain they make.
#pragma once

#include <reuleaux/io/joints.hpp>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace reuleaux::cli {

struct JointsCommandOptions {
  std::vector<std::string> files;
  bool json = false;
  std::string chain, urdf;
  io::JointOptions joints;
  io::PartOptions load;
};

void add_joints(CLI::App& app, JointsCommandOptions& o);
int run_joints(const JointsCommandOptions& o);

}  // namespace reuleaux::cli
