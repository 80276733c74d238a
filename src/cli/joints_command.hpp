// reuleaux joints: the lower pairs between touching parts, and the chain they make.
#pragma once

#include <reuleaux/assembly/joints.hpp>
#include <reuleaux/pipeline/pipeline.hpp>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace reuleaux::cli {

struct JointsCommandOptions {
  std::vector<std::string> files;
  bool json = false;
  bool split_bodies = false;  ///< each file's connected bodies as parts
  std::string chain, urdf;
  std::string html;          ///< the joints page (report::joints_page)
  assembly::ChainPath path;  ///< of --chain: --base, --tip
  assembly::JointOptions joints;
  pipeline::PipelineOptions pipeline;  ///< the load options and the tolerance, as analyze has them
};

void add_joints(CLI::App& app, JointsCommandOptions& o);
int run_joints(const JointsCommandOptions& o);

}  // namespace reuleaux::cli
