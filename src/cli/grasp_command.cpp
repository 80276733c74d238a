#include "grasp_command.hpp"

#include "args.hpp"
#include "progress.hpp"

#include <reuleaux/report/format.hpp>
#include <reuleaux/report/grasp_report.hpp>
#include <reuleaux/report/html.hpp>
#include <reuleaux/report/report.hpp>

#include <reuleaux/grasp/grasp.hpp>
#include <reuleaux/grasp/certificate.hpp>
#include <reuleaux/grasp/refine.hpp>
#include <reuleaux/pipeline/part.hpp>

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
    if (!p.allFinite() || !n.allFinite() || !(n.norm() > 0))
      throw std::runtime_error(path + ": " + where + ": needs a finite point and a non-zero normal");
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
  if (int(out.size()) > max_fingers)
    throw std::runtime_error(path + ": " + std::to_string(out.size()) + " contacts; at most " + std::to_string(max_fingers) + " are rated");
  return out;
}

// A box "x0,y0,z0,x1,y1,z1" of --exclude-box.
Eigen::AlignedBox3d box(const std::string& b) {
  const std::vector<double> v = numbers(b, "--exclude-box");
  if (v.size() != 6) throw std::invalid_argument("--exclude-box takes 6 numbers (x0,y0,z0,x1,y1,z1), got " + std::to_string(v.size()));
  const Eigen::Vector3d a(v[0], v[1], v[2]), c(v[3], v[4], v[5]);
  return Eigen::AlignedBox3d(a.cwiseMin(c), a.cwiseMax(c));
}

}  // namespace

void add_grasp(CLI::App& app, GraspCommandOptions& o) {
  auto* c = app.add_subcommand("grasp",
                               "A frictionless grasp of a closed mesh, certified by form closure, with its quality; or the rating of given contacts");
  c->add_option("FILE", o.file, "The part: a closed mesh in any format analyze reads (any part with --contacts)")->required();
  c->add_option("--fingers", o.fingers, "Number of fingers, 7 (the least that can hold a part without friction) to 12")
      ->capture_default_str()
      ->check(CLI::Range(7, max_fingers));
  c->add_option("--candidates", o.candidates, "Surface points drawn by area as contact candidates")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--random-sets", o.random_sets, "Random finger sets tried before the local search")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--seed", o.seed, "Random seed")->capture_default_str();
  c->add_option("--torque-length", o.torque_length, "Length the torques are divided by in ε, file units (default: the part's RMS radius)")
      ->check(CLI::PositiveNumber);
  c->add_option("--min-distance", o.min_distance, "Least distance between fingers, file units")->capture_default_str()->check(CLI::NonNegativeNumber);
  c->add_option("--edge-clearance", o.edge_clearance,
                "No finger nearer a sharp (over 30°) or open edge than this fraction of the part's RMS radius (0: anywhere)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--exclude-faces", o.excluded_faces, "Faces no finger may touch (0-based indices, comma-separated)")->delimiter(',');
  c->add_option("--exclude-box", o.exclude_boxes, "No finger on faces whose centroid is in the box x0,y0,z0,x1,y1,z1 (file units; repeatable)");
  c->add_flag("--no-refine", o.no_refine, "Skip the continuous refinement (Ipopt) after the discrete search");
  c->add_option("--contacts", o.contacts_file,
                "Rate these contacts instead of synthesising: JSON (as this command prints) or text lines 'x y z nx ny nz', normals "
                "pointing into the part");
  c->add_flag("--json", o.json, "Print JSON");
  c->add_option("--html", o.html,
                "Also write an HTML page here: the part in 3D with the fingers and the directions they push, ε, "
                "its symmetry and spectrum (opens offline in a browser)");
  add_pipeline_options(c, o.pipeline);
  c->footer(
      "ε is the Ferrari–Canny quality: the radius of the largest ball about the origin inside the convex hull of the contact\n"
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
    TerminalProgress progress(!o.json, o.file);
    pipeline::Result r = pipeline::run_pipeline(o.file, o.pipeline, progress.callback());
    if (!r.ok()) throw std::runtime_error(r.error);
    pipeline::GraspRequest q;
    q.fingers = o.fingers, q.candidates = o.candidates, q.random_sets = o.random_sets, q.seed = o.seed;
    q.min_distance = o.min_distance, q.torque_length = o.torque_length, q.refine = !o.no_refine, q.edge_clearance = o.edge_clearance;
    q.excluded_faces = o.excluded_faces;
    for (const std::string& b : o.exclude_boxes) q.excluded_boxes.push_back(box(b));
    if (!o.contacts_file.empty()) q.contacts = read_contacts(o.contacts_file);
    const pipeline::GraspRun run = pipeline::grasp_part(r, q, progress.callback());
    progress.clear();
    const GraspOutcome g = report::grasp_report(r, q, run);
    std::cout << (o.json ? json_line(g.json) + "\n" : with_flags(g.text));
    if (!o.html.empty()) {
      const std::string page_text = g.text + "\n" + report::to_text(r);
      if (const std::string err = report::write_part_page(o.html, r, &g.json, &page_text); !err.empty()) throw std::runtime_error(err);
    }
    return g.found ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "reuleaux grasp: " << with_flags(e.what()) << "\n";
    return 2;
  }
}

}  // namespace reuleaux::cli
