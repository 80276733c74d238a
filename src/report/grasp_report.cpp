#include <reuleaux/report/grasp_report.hpp>
#include <reuleaux/lie/describe.hpp>

#include <reuleaux/report/format.hpp>

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace reuleaux::report {
namespace {

using nlohmann::json;

std::string fmt_percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100 * fraction);
  return buf;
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

GraspOutcome grasp_report(const pipeline::Result& r, const pipeline::GraspRequest& q, const pipeline::GraspRun& run) {
  const Analysis& a = *r.analysis;
  const Grasp& g = run.grasp;
  const ClosureCertificate& cert = run.certificate;
  const RefineReport& refine = run.refine;
  const bool refined = run.refined;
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
  if (q.contacts.empty()) {
    j["allowed_area_fraction"] = g.allowed_area_fraction;
    j["edge_clearance"] = q.edge_clearance * a.moments.frame.scale;
  }
  if (q.contacts.empty() && !g.contacts.empty()) {
    j["best_random_epsilon"] = g.best_random_epsilon;
    j["searched_epsilon"] = g.searched_epsilon;
    j["refined"] = refined;
    if (refined) j["refine"] = {{"rounds", refine.rounds}, {"face_crossings", refine.crossings}};
  }
  std::ostringstream text;
  const std::string unit = r.part ? unit_name(r.part->unit_in_metres) : "file units";
  if (g.found) {
    text << r.file << ": form closure with " << g.contacts.size() << " frictionless fingers, ε = " << g.quality.epsilon << "\n"
         << "  torques about " << format_vector(g.torque_origin) << " (the part's area centroid) divided by " << g.torque_scale
         << (q.torque_length > 0 ? " (the torque length given)" : " (its RMS radius)") << "\n";
    if (q.contacts.empty())
      text << "  fingers may go on " << fmt_percent(g.allowed_area_fraction) << " of the surface: at least "
           << q.edge_clearance * a.moments.frame.scale << " " << unit << " from every sharp or open edge"
           << (q.excluded_faces.empty() && q.excluded_boxes.empty() ? "" : ", outside the excluded faces") << "\n";
    if (q.contacts.empty())
      text << "  ε: best of " << q.random_sets << " random sets " << g.best_random_epsilon << ", after local search " << g.searched_epsilon
           << (refined ? ", refined on the surface (" + std::to_string(refine.rounds) + " Ipopt rounds)" : std::string()) << "\n";
    for (const Contact& c : g.contacts)
      text << "  finger at " << format_vector(c.point) << " pushing along " << format_vector(c.normal)
           << (c.face >= 0 ? ", face " + std::to_string(c.face) : std::string()) << "\n";
    text << "  certificate (exact LP): the wrenches balance with multipliers " << cert.multipliers.transpose() << " (all ≥ 1), rank 6\n";
  } else {
    text << r.file << ": no grasp — " << g.reason << "\n";
    if (q.contacts.empty() && sym.dof() == 0)
      text << "  fingers may go on " << fmt_percent(g.allowed_area_fraction) << " of the surface (edge clearance "
           << q.edge_clearance * a.moments.frame.scale << " " << unit << ")\n";
    if (!g.contacts.empty()) {
      const Twist<double>& e = cert.escape;
      text << "  every contact lets the part move with the twist ω = " << format_vector(e.omega()) << ", v = " << format_vector(e.v()) << "\n";
    }
  }
  GraspOutcome out;
  out.found = g.found, out.json = std::move(j), out.text = text.str();
  return out;
}

}  // namespace reuleaux::report
