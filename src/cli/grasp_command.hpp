// `reuleaux grasp`: synthesise, refine and certify a frictionless grasp, or certify given contacts.
#pragma once

#include <reuleaux/pipeline/pipeline.hpp>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace reuleaux::cli {

struct GraspCommandOptions {
  std::string file;
  int fingers = 7, candidates = 2000, random_sets = 1000;
  unsigned seed = 1;
  double min_distance = 0;
  double edge_clearance = 0.03;
  double torque_length = 0;  ///< 0: the part's RMS radius
  std::vector<int> excluded_faces;
  std::vector<std::string> exclude_boxes;
  std::string contacts_file;  ///< certify these contacts instead of synthesising
  std::string html;           ///< also write the HTML page here
  bool no_refine = false, json = false;
  pipeline::PipelineOptions pipeline;  ///< loading and the symmetry analysis, as for `analyze`
};

void add_grasp(CLI::App& app, GraspCommandOptions& o);
int run_grasp(const GraspCommandOptions& o);

}  // namespace reuleaux::cli
