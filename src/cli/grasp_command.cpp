#include "grasp_command.hpp"

#include "args.hpp"

#include <reuleaux/report/format.hpp>
#include <reuleaux/report/html.hpp>
#include <reuleaux/report/report.hpp>

#include <reuleaux/grasp/grasp.hpp>
#include <reuleaux/grasp/certificate.hpp>
#include <reuleaux/grasp/refine.hpp>
#include <reuleaux/io/part.hpp>

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <sstream>

namespace reuleaux::cli {
namespace {

using namespace reuleaux::report;

using nlohmann::json;

// Contacts from JSON (an array of {"point": [x,y,z], "normal": [x,y,z]}, or an object holding one
// under "contacts", as `reuleaux grasp --json` prints) or text (x y z nx ny nz per line, # comments).
std::vector<Contact> read_contacts(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::vector<Contact> out;
  auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n, int face, const std::string& where) {
    if (!p.allFinite() || !n.allFinite() || !(n.norm() > 0)) throw std::runtime_error(path + ": " + where + ": needs a finite point and a non-zero normal");
    out.push_back({p, n.normalized(), face});
  };
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && (text[first] == '[' || text[first] == '{')) {
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception& e) {
      throw std::runtime_error(path + ": not valid JSON: " + e.what());
    }
    const json& list = j.is_object() ? j.value("contacts", json::array()) : j;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const json& c = list[i];
      try {
        const auto p = c.at("point").get<std::vector<double>>(), n = c.at("normal").get<std::vector<double>>();
        if (p.size() != 3 || n.size() != 3) throw std::runtime_error("point and normal take 3 numbers");
        add({p[0], p[1], p[2]}, {n[0], n[1], n[2]}, c.value("face", -1), "contact " + std::to_string(i));
      } catch (const json::exception& e) {
        throw std::runtime_error(path + ": contact " + std::to_string(i) + ": " + e.what());
      }
    }
  } else {
    std::istringstream lines(text);
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number) {
      if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      if (line.find_first_not_of(" \t\r,") == std::string::npos) continue;
      for (char& ch : line)
        if (ch == ',') ch = ' ';
      std::istringstream row(line);
      double v[6];
      for (double& x : v)
        if (!(row >> x)) throw std::runtime_error(path + ":" + std::to_string(number) + ": expected 6 numbers: x y z nx ny nz");
      add({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, -1, "line " + std::to_string(number));
    }
  }
  if (out.empty()) throw std::runtime_error(path + ": no contacts");
  if (int(out.size()) > max_fingers) throw std::runtime_error(path + ": " + std::to_string(out.size()) + " contacts; at most " + std::to_string(max_fingers) + " are rated");
  return out;
}

// Faces whose centroid lies in any of the boxes "x0,y0,z0,x1,y1,z1".
std::vector<int> faces_in_boxes(const TriangleMesh& mesh, const std::vector<std::string>& boxes) {
  std::vector<int> faces;
  for (const std::string& b : boxes) {
    const std::vector<double> v = numbers(b, "--exclude-box");
    if (v.size() != 6) throw std::invalid_argument("--exclude-box takes 6 numbers (x0,y0,z0,x1,y1,z1), got " + std::to_string(v.size()));
    const Eigen::Vector3d lo = Eigen::Vector3d(v[0], v[1], v[2]).cwiseMin(Eigen::Vector3d(v[3], v[4], v[5]));
    const Eigen::Vector3d hi = Eigen::Vector3d(v[0], v[1], v[2]).cwiseMax(Eigen::Vector3d(v[3], v[4], v[5]));
    for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
      const Eigen::Vector3d c = (mesh.vertices.col(mesh.faces(0, f)) + mesh.vertices.col(mesh.faces(1, f)) + mesh.vertices.col(mesh.faces(2, f))) / 3;
      if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) faces.push_back(int(f));
    }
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

void add_grasp(CLI::App& app, GraspCommandOptions& o) {
  auto* c = app.add_subcommand("grasp", "A frictionless grasp of a closed mesh, certified by form closure, with its quality; or the rating of given contacts");
  c->add_option("FILE", o.file, "The part: a closed mesh in any format analyze reads (any part with --contacts)")->required();
  c->add_option("--fingers", o.fingers, "Number of fingers, 7 (the least that can hold a part without friction) to 12")
      ->capture_default_str()
      ->check(CLI::Range(7, max_fingers));
  c->add_option("--candidates", o.candidates, "Surface points drawn by area as contact candidates")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--random-sets", o.random_sets, "Random finger sets tried before the local search")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--seed", o.seed, "Random seed")->capture_default_str();
  c->add_option("--torque-length", o.torque_length, "Length the torques are divided by in ε, file units (default: the part's RMS radius)")
      ->check(CLI::PositiveNumber);
  c->add_option("--min-distance", o.min_distance, "Least distance between fingers, file units")->capture_default_str()->check(CLI::NonNegativeNumber);
  c->add_option("--exclude-faces", o.excluded_faces, "Faces no finger may touch (0-based indices, comma-separated)")->delimiter(',');
  c->add_option("--exclude-box", o.exclude_boxes, "No finger on faces whose centroid is in the box x0,y0,z0,x1,y1,z1 (file units; repeatable)");
  c->add_flag("--no-refine", o.no_refine, "Skip the continuous refinement (Ipopt) after the discrete search");
  c->add_option("--contacts", o.contacts_file,
                "Rate these contacts instead of synthesising: JSON (as this command prints) or text lines 'x y z nx ny nz', normals "
                "pointing into the part");
  c->add_flag("--json", o.json, "Print JSON");
  c->add_option("--html", o.html, "Also write an HTML page here: the part in 3D with the fingers and the directions they push, ε, "
                                  "its symmetry and spectrum (opens offline in a browser)");
  add_pipeline_options(c, o.pipeline);
  c->footer("ε is the Ferrari–Canny quality: the radius of the largest ball about the origin inside the convex hull of the contact\n"
            "wrenches (p − c) × n / L and n, with c the part's area centroid and L its RMS radius or --torque-length (both\n"
            "reported). The certificate is an exact linear program: rank 6 and multipliers k ≥ 1 that balance the wrenches.\n"
            "Without closure a twist that every contact allows is given. A part with a continuous symmetry has no grasp: its\n"
            "symmetry twist is reported.\n"
            "Exit status: 0 form closure, 1 none, 2 usage or input error.\n"
            "Examples:\n  reuleaux grasp meshes/generated/box.off --json\n  reuleaux grasp part.stl --fingers 9 --exclude-box -1,-1,0.9,1,1,2\n"
            "  reuleaux grasp part.stl --contacts fingers.txt");
}

int run_grasp(const GraspCommandOptions& o) {
  try {
    // The same pipeline as `analyze`, with the same options (--tolerance, --normals, …).
    io::Result r = io::run_pipeline(o.file, o.pipeline);
    if (!r.ok()) throw std::runtime_error(r.error);
    const io::Part& part = *r.part;
    const Analysis& a = *r.analysis;
    Frame torques = a.moments.frame;
    if (o.torque_length > 0) torques.scale = o.torque_length;
    Grasp g;
    ClosureCertificate cert;
    RefineReport refine;
    bool refined = false;
    if (!o.contacts_file.empty()) {
      g.contacts = read_contacts(o.contacts_file);
      g.torque_scale = torques.scale, g.torque_origin = torques.centroid;
      g.quality = grasp_quality(g.contacts, g.torque_scale, g.torque_origin);
    } else {
      if (part.kind != io::PartKind::mesh) throw std::runtime_error(o.file + ": grasp synthesis needs a closed mesh (to know inside from outside), not a point cloud; use --contacts to rate given contacts");
      if (!part.closed)
        throw std::runtime_error(
            o.file + ": grasp synthesis needs a closed mesh (to know inside from outside), and this one is not: " +
            (part.boundary_edges > 0 ? std::to_string(part.boundary_edges) +
                                           " edges have one face after welding and closing T-junctions, the largest gap at " + part.largest_gap
                                     : std::string("some edges have three or more faces (non-manifold)")) +
            "; use --contacts to rate given contacts");
      GraspOptions opt;
      opt.fingers = o.fingers, opt.candidates = o.candidates, opt.random_sets = o.random_sets, opt.seed = o.seed;
      opt.min_distance = o.min_distance;
      opt.excluded_faces = o.excluded_faces;
      for (int f : o.excluded_faces)
        if (f < 0 || f >= part.mesh.faces.cols()) throw std::invalid_argument("--exclude-faces: no face " + std::to_string(f) + " (the mesh has " + std::to_string(part.mesh.faces.cols()) + ")");
      for (int f : faces_in_boxes(part.mesh, o.exclude_boxes)) opt.excluded_faces.push_back(f);
      g = synthesise_grasp(part.mesh, a.symmetry(), torques, opt);
      if (g.found && !o.no_refine) g = refine_grasp(part.mesh, g, opt, 40, &refine), refined = true;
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
    json j = {{"file", o.file},
              {"found", g.found},
              {"reason", g.reason.empty() ? json(nullptr) : json(g.reason)},
              {"symmetry", to_string(sym.pair)},
              {"contacts", contacts},
              {"epsilon", g.quality.epsilon},
              {"torque_scale", g.torque_scale},
              {"torque_origin", vec(g.torque_origin)}};
    if (!g.contacts.empty()) j["certificate"] = certificate_json(cert);
    if (sym.dof() > 0) j["defeating_twist"] = vec6(sym.twists[0]);
    if (o.contacts_file.empty() && !g.contacts.empty()) {
      j["best_random_epsilon"] = g.best_random_epsilon;
      j["searched_epsilon"] = g.searched_epsilon;
      j["refined"] = refined;
      if (refined) j["refine"] = {{"rounds", refine.rounds}, {"face_crossings", refine.crossings}};
    }
    std::ostringstream text;
    if (g.found) {
      text << o.file << ": form closure with " << g.contacts.size() << " frictionless fingers, ε = " << g.quality.epsilon << "\n"
           << "  torques about " << format_vector(g.torque_origin) << " (the part's area centroid) divided by " << g.torque_scale
           << (o.torque_length > 0 ? " (--torque-length)" : " (its RMS radius)") << "\n";
      if (o.contacts_file.empty())
        text << "  ε: best of " << o.random_sets << " random sets " << g.best_random_epsilon << ", after local search " << g.searched_epsilon
             << (refined ? ", refined on the surface (" + std::to_string(refine.rounds) + " Ipopt rounds)" : std::string()) << "\n";
      for (const Contact& c : g.contacts) text << "  finger at " << format_vector(c.point) << " pushing along " << format_vector(c.normal) << (c.face >= 0 ? ", face " + std::to_string(c.face) : std::string()) << "\n";
      text << "  certificate (exact LP): the wrenches balance with multipliers " << cert.multipliers.transpose() << " (all ≥ 1), rank 6\n";
    } else {
      text << o.file << ": no grasp — " << g.reason << "\n";
      if (!g.contacts.empty() && o.contacts_file.size()) {
        const Twist<double>& e = cert.escape;
        text << "  every contact lets the part move with the twist ω = " << format_vector(e.omega()) << ", v = " << format_vector(e.v()) << "\n";
      }
    }
    std::cout << (o.json ? json_line(j) + "\n" : text.str());
    if (!o.html.empty()) {
      const std::string page_text = text.str() + "\n" + report::to_text(r);
      if (const std::string err = report::write_part_page(o.html, r, o.pipeline, &j, &page_text); !err.empty()) throw std::runtime_error(err);
    }
    return g.found ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "reuleaux grasp: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace reuleaux::cli
