// reuleaux visibility: what a camera or scanner at given poses cannot see move, and where to look from.
#pragma once

#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/visibility/visibility.hpp>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace reuleaux::cli {

struct VisibilityCommandOptions {
  std::string file;
  std::vector<std::string> views;  ///< "x,y,z" or "x,y,z,qw,qx,qy,qz"
  std::string target;              ///< "x,y,z"; empty: the part's centroid
  double fov_deg = 0;
  bool json = false;
  std::string html;  ///< the visibility page (report::visibility_page)
  visibility::VisibilityRequest request;
  pipeline::PipelineOptions pipeline;
};

void add_visibility(CLI::App& app, VisibilityCommandOptions& o);
int run_visibility(VisibilityCommandOptions& o);

}  // namespace reuleaux::cli
