// The grasp of a part, as `reuleaux grasp` and the Python package report it: synthesis (or the
// rating of given contacts), continuous refinement, the exact form-closure certificate, and the
// JSON object and text of the result.
#pragma once

#include <reuleaux/grasp/grasp.hpp>
#include <reuleaux/io/pipeline.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace reuleaux::report {

struct GraspRequest {
  int fingers = 7, candidates = 2000, random_sets = 1000;
  unsigned seed = 1;
  double min_distance = 0;
  double torque_length = 0;  ///< 0: the part's RMS radius
  std::vector<int> excluded_faces;
  std::vector<Eigen::AlignedBox3d> excluded_boxes;  ///< no finger on faces whose centroid is inside
  std::vector<Contact> contacts;  ///< rate these instead of synthesising (empty: synthesise)
  bool refine = true;
};

struct GraspOutcome {
  bool found = false;
  nlohmann::json json;  ///< as `reuleaux grasp --json` prints it
  std::string text;     ///< as `reuleaux grasp` prints it
};

/// The grasp of an analysed part (r.ok(), precondition). Throws std::runtime_error for a part that
/// cannot be grasped by synthesis (a cloud, an open mesh: the message says why and what to do)
/// and std::invalid_argument for excluded faces the mesh does not have.
GraspOutcome grasp_part(const io::Result& r, const GraspRequest& request);

}  // namespace reuleaux::report
