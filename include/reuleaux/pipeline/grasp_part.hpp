// The grasp stage of the pipeline for an analysed part: synthesis (or the rating of given
// contacts), continuous refinement on the surface (Ipopt) and the exact form-closure certificate
// (CGAL). report/grasp_report.hpp says it in JSON and text.
#pragma once

#include <reuleaux/grasp/certificate.hpp>
#include <reuleaux/grasp/grasp.hpp>
#include <reuleaux/grasp/refine.hpp>
#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/util/progress.hpp>

#include <vector>

namespace reuleaux::pipeline {

struct GraspRequest {
  int fingers = 7, candidates = 2000, random_sets = 1000;
  unsigned seed = 1;
  double min_distance = 0;
  double torque_length = 0;  ///< 0: the part's RMS radius
  std::vector<int> excluded_faces;
  std::vector<Eigen::AlignedBox3d> excluded_boxes;  ///< no finger on faces whose centroid is inside
  std::vector<Contact> contacts;                    ///< rate these instead of synthesising (empty: synthesise); each must lie on the surface
  /// Fingers keep this far from sharp and open edges, as a fraction of the part's RMS radius
  /// (3 %: a fingertip's own size on a hand-sized part); 0 lets them sit on edges and corners.
  double edge_clearance = 0.03;
  bool refine = true;
};

struct GraspRun {
  Grasp grasp;
  ClosureCertificate certificate;  ///< when the grasp has contacts
  RefineReport refine;
  bool refined = false;
};

/// The grasp of an analysed part (r.ok(), precondition); `progress` is told each stage (synthesis,
/// refinement, the certificate). The exact certificate has the last word
/// on `grasp.found`. Throws std::runtime_error for a part that cannot be grasped by synthesis (a
/// cloud, an open mesh: the message says why and that given contacts can still be rated) and
/// std::invalid_argument for excluded faces the mesh does not have (the message names the option
/// `excluded_faces`) and for given contacts that are not on the surface (farther from it than
/// 0.5 % of the part's RMS radius plus its noise or tessellation error; the message names each).
GraspRun grasp_part(const Result& r, const GraspRequest& request, const util::Progress& progress = {});

}  // namespace reuleaux::pipeline
