#include <reuleaux/pipeline/grasp_part.hpp>

#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/lie/describe.hpp>
#include <reuleaux/spatial/mesh_distance.hpp>
#include <reuleaux/spatial/sample_distance.hpp>

#include <cmath>

#include <stdexcept>
#include <string>

namespace reuleaux::pipeline {
namespace {

// Faces whose centroid lies in any of the boxes.
std::vector<int> faces_in_boxes(const TriangleMesh& mesh, const std::vector<Eigen::AlignedBox3d>& boxes) {
  std::vector<int> faces;
  for (const Eigen::AlignedBox3d& box : boxes)
    for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
      const Eigen::Vector3d c = (mesh.vertices.col(mesh.faces(0, f)) + mesh.vertices.col(mesh.faces(1, f)) + mesh.vertices.col(mesh.faces(2, f))) / 3;
      if (box.contains(c)) faces.push_back(int(f));
    }
  return faces;
}

}  // namespace

GraspRun grasp_part(const Result& r, const GraspRequest& q, const util::Progress& progress) {
  const Part& part = *r.part;
  const Analysis& a = *r.analysis;
  Frame torques = a.moments.frame;
  if (q.torque_length > 0) torques.scale = q.torque_length;
  GraspRun run;
  Grasp& g = run.grasp;
  ClosureCertificate& cert = run.certificate;
  if (!q.contacts.empty()) {
    // Contacts must touch the part: rated anywhere else they say nothing about it.
    Eigen::Matrix3Xd points(3, Eigen::Index(q.contacts.size()));
    for (std::size_t i = 0; i < q.contacts.size(); ++i) points.col(Eigen::Index(i)) = q.contacts[i].point;
    const bool mesh = part.kind == PartKind::mesh;
    const Eigen::VectorXd off = mesh ? spatial::mesh_distance(part.mesh)(points) : spatial::sample_distance(part.samples)(points);
    const double slack = 0.005 * a.moments.frame.scale + 3 * (mesh ? tessellation_deviation(part.mesh) : part.samples.position_noise);
    for (std::size_t i = 0; i < q.contacts.size(); ++i)
      if (!(off(Eigen::Index(i)) <= slack))
        throw std::invalid_argument("contact " + std::to_string(i) + " at " + format_vector(q.contacts[i].point) + " is not on the part: " +
                                    (std::isfinite(off(Eigen::Index(i))) ? std::to_string(off(Eigen::Index(i))) + " from its surface"
                                                                         : std::string("beyond the scanned surface")) +
                                    " (at most " + std::to_string(slack) + ", file units)");
    g.contacts = q.contacts;
    g.torque_scale = torques.scale, g.torque_origin = torques.centroid;
    g.quality = grasp_quality(g.contacts, g.torque_scale, g.torque_origin);
  } else {
    if (part.kind != PartKind::mesh)
      throw std::runtime_error(r.file +
                               ": grasp synthesis needs a closed mesh (to know inside from outside), not a point cloud; given contacts can still be "
                               "rated (option contacts)");
    if (!part.closed)
      throw std::runtime_error(r.file + ": grasp synthesis needs a closed mesh (to know inside from outside), and this one is not: " +
                               (part.boundary_edges > 0
                                    ? std::to_string(part.boundary_edges) +
                                          " edges have one face after welding and closing T-junctions, the largest gap at " + part.largest_gap
                                    : std::string("some edges have three or more faces (non-manifold)")) +
                               "; given contacts can still be rated (option contacts)");
    GraspOptions opt;
    opt.fingers = q.fingers, opt.candidates = q.candidates, opt.random_sets = q.random_sets, opt.seed = q.seed;
    opt.min_distance = q.min_distance;
    opt.excluded_faces = q.excluded_faces;
    opt.edge_clearance = q.edge_clearance * a.moments.frame.scale;
    for (int f : q.excluded_faces)
      if (f < 0 || f >= part.mesh.faces.cols())
        throw std::invalid_argument("no face " + std::to_string(f) + " to exclude (option excluded_faces): the mesh has " +
                                    std::to_string(part.mesh.faces.cols()));
    for (int f : faces_in_boxes(part.mesh, q.excluded_boxes)) opt.excluded_faces.push_back(f);
    util::report(progress, "synthesising " + std::to_string(q.fingers) + " fingers from " + std::to_string(q.candidates) + " candidates");
    g = synthesise_grasp(part.mesh, a.symmetry(), torques, opt);
    if (g.found && q.refine) {
      util::report(progress, "refining the contacts on the surface");
      g = refine_grasp(part.mesh, g, opt, 40, &run.refine), run.refined = true;
    }
  }
  if (!g.contacts.empty()) {
    // The exact LP has the last word on closure (ε > 0 is computed in floating point).
    util::report(progress, "certifying form closure (exact LP)");
    cert = certify_form_closure(g.contacts, g.torque_scale, g.torque_origin);
    if (cert.form_closure)
      g.reason.clear();
    else if (g.quality.form_closure)
      g.reason = "the contacts fail the exact certificate (ε is within rounding of 0)";
    else if (g.reason.empty())
      g.reason =
          cert.rank < 6 ? "the contact wrenches have rank " + std::to_string(cert.rank) + " < 6" : "the contacts do not balance with positive forces";
    g.found = cert.form_closure;
  }
  return run;
}

}  // namespace reuleaux::pipeline
