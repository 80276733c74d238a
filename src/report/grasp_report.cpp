#include <reuleaux/report/grasp_report.hpp>

#include <reuleaux/grasp/certificate.hpp>
#include <reuleaux/grasp/refine.hpp>
#include <reuleaux/report/format.hpp>

#include <sstream>
#include <stdexcept>

namespace reuleaux::report {
namespace {

using nlohmann::json;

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

json certificate_json(const ClosureCertificate& c) {
  json j = {{"form_closure", c.form_closure}, {"rank", c.rank}, {"method", "exact LP: rank 6 and k >= 1 with W k = 0 (CGAL, Gmpzf)"}};
  if (c.form_closure)
    j["multipliers"] = std::vector<double>(c.multipliers.data(), c.multipliers.data() + c.multipliers.size());
  else
    j["escape"] = vec6(c.escape);
  return j;
}

}  // namespace

GraspOutcome grasp_part(const io::Result& r, const GraspRequest& q) {
    const io::Part& part = *r.part;
    const Analysis& a = *r.analysis;
    Frame torques = a.moments.frame;
    if (q.torque_length > 0) torques.scale = q.torque_length;
    Grasp g;
    ClosureCertificate cert;
    RefineReport refine;
    bool refined = false;
    if (!q.contacts.empty()) {
      g.contacts = q.contacts;
      g.torque_scale = torques.scale, g.torque_origin = torques.centroid;
      g.quality = grasp_quality(g.contacts, g.torque_scale, g.torque_origin);
    } else {
      if (part.kind != io::PartKind::mesh) throw std::runtime_error(r.file + ": grasp synthesis needs a closed mesh (to know inside from outside), not a point cloud; use --contacts to rate given contacts");
      if (!part.closed)
        throw std::runtime_error(
            r.file + ": grasp synthesis needs a closed mesh (to know inside from outside), and this one is not: " +
            (part.boundary_edges > 0 ? std::to_string(part.boundary_edges) +
                                           " edges have one face after welding and closing T-junctions, the largest gap at " + part.largest_gap
                                     : std::string("some edges have three or more faces (non-manifold)")) +
            "; use --contacts to rate given contacts");
      GraspOptions opt;
      opt.fingers = q.fingers, opt.candidates = q.candidates, opt.random_sets = q.random_sets, opt.seed = q.seed;
      opt.min_distance = q.min_distance;
      opt.excluded_faces = q.excluded_faces;
      for (int f : q.excluded_faces)
        if (f < 0 || f >= part.mesh.faces.cols()) throw std::invalid_argument("--exclude-faces: no face " + std::to_string(f) + " (the mesh has " + std::to_string(part.mesh.faces.cols()) + ")");
      for (int f : faces_in_boxes(part.mesh, q.excluded_boxes)) opt.excluded_faces.push_back(f);
      g = synthesise_grasp(part.mesh, a.symmetry(), torques, opt);
      if (g.found && q.refine) g = refine_grasp(part.mesh, g, opt, 40, &refine), refined = true;
    }
    if (!g.contacts.empty()) {
      // The exact LP has the last word on closure (ε > 0 is computed in floating point).
      cert = certify_form_closure(g.contacts, g.torque_scale, g.torque_origin);
      if (cert.form_closure)
        g.reason.clear();
      else if (g.quality.form_closure)
        g.reason = "the contacts fail the exact certificate (ε is within rounding of 0)";
      else if (g.reason.empty())
        g.reason = cert.rank < 6 ? "the contact wrenches have rank " + std::to_string(cert.rank) + " < 6" : "the contacts do not balance with positive forces";
      g.found = cert.form_closure;
    }
    const Symmetry& sym = a.symmetry();
    json contacts = json::array();
    for (const Contact& c : g.contacts) contacts.push_back({{"point", vec(c.point)}, {"normal", vec(c.normal)}, {"face", c.face}});
    json j = {{"file", r.file},
              {"found", g.found},
              {"reason", g.reason.empty() ? json(nullptr) : json(g.reason)},
              {"symmetry", to_string(sym.pair)},
              {"contacts", contacts},
              {"epsilon", g.quality.epsilon},
              {"torque_scale", g.torque_scale},
              {"torque_origin", vec(g.torque_origin)}};
    if (!g.contacts.empty()) j["certificate"] = certificate_json(cert);
    if (sym.dof() > 0) j["defeating_twist"] = vec6(sym.twists[0]);
    if (q.contacts.empty() && !g.contacts.empty()) {
      j["best_random_epsilon"] = g.best_random_epsilon;
      j["searched_epsilon"] = g.searched_epsilon;
      j["refined"] = refined;
      if (refined) j["refine"] = {{"rounds", refine.rounds}, {"face_crossings", refine.crossings}};
    }
    std::ostringstream text;
    if (g.found) {
      text << r.file << ": form closure with " << g.contacts.size() << " frictionless fingers, ε = " << g.quality.epsilon << "\n"
           << "  torques about " << format_vector(g.torque_origin) << " (the part's area centroid) divided by " << g.torque_scale
           << (q.torque_length > 0 ? " (--torque-length)" : " (its RMS radius)") << "\n";
      if (q.contacts.empty())
        text << "  ε: best of " << q.random_sets << " random sets " << g.best_random_epsilon << ", after local search " << g.searched_epsilon
             << (refined ? ", refined on the surface (" + std::to_string(refine.rounds) + " Ipopt rounds)" : std::string()) << "\n";
      for (const Contact& c : g.contacts) text << "  finger at " << format_vector(c.point) << " pushing along " << format_vector(c.normal) << (c.face >= 0 ? ", face " + std::to_string(c.face) : std::string()) << "\n";
      text << "  certificate (exact LP): the wrenches balance with multipliers " << cert.multipliers.transpose() << " (all ≥ 1), rank 6\n";
    } else {
      text << r.file << ": no grasp — " << g.reason << "\n";
      if (!g.contacts.empty() && !q.contacts.empty()) {
        const Twist<double>& e = cert.escape;
        text << "  every contact lets the part move with the twist ω = " << format_vector(e.omega()) << ", v = " << format_vector(e.v()) << "\n";
      }
    }
    GraspOutcome out;
    out.found = g.found, out.json = std::move(j), out.text = text.str();
    return out;
}

}  // namespace reuleaux::report
