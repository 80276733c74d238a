#include "visibility_command.hpp"

#include "args.hpp"
#include "progress.hpp"

#include <reuleaux/report/format.hpp>
#include <reuleaux/report/html.hpp>
#include <reuleaux/report/report.hpp>

#include <iostream>

namespace reuleaux::cli {

void add_visibility(CLI::App& app, VisibilityCommandOptions& o) {
  auto* c = app.add_subcommand("visibility", "Which motions a camera or scanner at given poses cannot see, and where to put cameras");
  c->add_option("FILE", o.file, "A mesh (its visible surface is found by ray casting) or a point cloud (a scan: its points are the view)")
      ->required();
  c->add_option("--view", o.views,
                "A camera: x,y,z (its eye, looking at --target) or x,y,z,qw,qx,qy,qz (eye and orientation, camera to world; the "
                "optical axis is the camera's +z). Repeat for several views; they are also analysed together")
      ->take_all();
  c->add_option("--target", o.target, "x,y,z the cameras of the x,y,z form look at (default: the part's centroid)");
  c->add_option("--fov", o.fov_deg,
                "Full apex angle of each camera's cone of view, degrees (default 180: what is in front of the camera; 360: every direction)")
      ->check(CLI::Range(0.0, 360.0));
  c->add_flag("--json", o.json, "JSON (schema reuleaux/visibility-1)");
  c->add_option("--html", o.html,
                "Also write the visibility page here: the cameras as frusta, the surface coloured by the views that see it, and "
                "the motions each view and all together cannot see, played in place (opens offline in a browser)");
  c->add_option("--plan", o.request.plan,
                "Choose this many views from a sphere of candidate eyes that together leave the weakest motion "
                "as strongly seen as possible")
      ->check(CLI::Range(0, 64));
  c->add_option("--candidates", o.request.candidates, "Candidate eyes on the sphere for --plan")->capture_default_str()->check(CLI::Range(1, 2000));
  c->add_option("--distance", o.request.distance,
                "Distance of the candidate eyes from the centroid, file units (default: 3 × the "
                "part's bounding radius)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--registration-threshold", o.request.options.registration_threshold,
                "Registration (ICP point-to-plane) is degenerate along motions whose sqrt(λ) is below this, in radians like --tolerance")
      ->capture_default_str()
      ->check(CLI::Range(1e-9, 1.0));
  c->add_option("--samples", o.request.options.samples, "About this many surface samples per mesh for ray casting (every face gets one at least)")
      ->capture_default_str()
      ->check(CLI::Range(100, 10000000));
  add_pipeline_options(c, o.pipeline, /*patches=*/false);
  c->footer(
      "A motion is invisible from a view when its velocity is tangent to every surface point the view sees: the null space of\n"
      "the moment matrix of the visible normal lines. The same motions are those along which registering the view to a model\n"
      "(ICP point-to-plane) is degenerate; weakly seen ones (sqrt(λ) under --registration-threshold) are listed too.\n"
      "Examples:\n  reuleaux visibility box.stl --view 0,0,5 --view 3,3,3\n"
      "  reuleaux visibility bracket.obj --plan 3 --json\n  reuleaux visibility scan.pcd\n"
      "Exit status: 0 done, 1 the file could not be read, 2 usage error.");
}

namespace {

visibility::Camera parse_view(const std::string& text, const std::optional<Eigen::Vector3d>& target, double fov) {
  const std::vector<double> x = numbers(text, "--view");
  if (x.size() != 3 && x.size() != 7) throw std::invalid_argument("--view " + text + ": give x,y,z or x,y,z,qw,qx,qy,qz");
  visibility::Camera c;
  c.eye = Eigen::Vector3d(x[0], x[1], x[2]);
  c.fov_deg = fov;
  if (x.size() == 7) {
    const Eigen::Quaterniond q(x[3], x[4], x[5], x[6]);
    if (!(q.norm() > 1e-12) || !std::isfinite(q.norm())) throw std::invalid_argument("--view " + text + ": the quaternion is zero");
    c.orientation = q.normalized();
  }
  if (!c.eye.allFinite()) throw std::invalid_argument("--view " + text + ": not a finite point");
  c.target = target;  // none: the part's centroid (analyze_views)
  return c;
}

}  // namespace

int run_visibility(VisibilityCommandOptions& o) {
  visibility::VisibilityRequest& req = o.request;
  TerminalProgress progress(!o.json, o.file);
  const util::Progress told = progress.callback();
  auto fail = [&](const std::string& what, int status) {
    progress.clear();  // a failure is said on a line of its own
    const std::string message = with_flags(what);
    if (o.json) std::cout << report::json_line({{"schema", "reuleaux/visibility-1"}, {"file", o.file}, {"ok", false}, {"error", message}}) << "\n";
    std::cerr << "reuleaux: " << message << "\n";
    return status;
  };
  std::optional<Eigen::Vector3d> target;
  try {
    if (!o.target.empty()) {
      const std::vector<double> t = numbers(o.target, "--target");
      if (t.size() != 3 || !std::isfinite(t[0] + t[1] + t[2])) throw std::invalid_argument("--target " + o.target + ": give x,y,z");
      target = Eigen::Vector3d(t[0], t[1], t[2]);
    }
    for (const std::string& v : o.views) req.views.push_back(parse_view(v, target, o.fov_deg));
  } catch (const std::invalid_argument& e) {
    return fail(e.what(), 2);
  }
  pipeline::Part part;
  try {
    util::report(told, "reading the file and preparing its surface");
    part = pipeline::load_part(o.file, o.pipeline.load);
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  }
  if (part.kind == pipeline::PartKind::mesh && req.views.empty() && req.plan == 0)
    return fail(o.file + ": give --view EYE (or --plan N) to say where the camera is", 2);
  if (part.kind == pipeline::PartKind::points && req.plan > 0) return fail(o.file + ": --plan needs a mesh (a scan shows only what it shows)", 2);
  if (part.kind == pipeline::PartKind::points && !req.views.empty())
    return fail(o.file + ": a point cloud is already one view, its points what the scanner saw; --view and --fov apply to meshes", 2);
  visibility::VisibilityReport r;
  try {
    util::report(told, "ray casting and analysing the views");
    r = visibility::analyze_views(part, req, o.pipeline.analysis, told);
    progress.clear();
  } catch (const std::invalid_argument& e) {
    return fail(o.file + ": " + e.what(), 2);
  } catch (const std::exception& e) {
    return fail(o.file + ": " + e.what(), 1);
  }
  if (o.json)
    std::cout << report::json_line(report::visibility_json(part, r, req)) << "\n";
  else
    std::cout << report::visibility_text(part, r, req);
  if (!o.html.empty())
    if (const std::string err = report::write_file(o.html, report::visibility_page(part, r, req)); !err.empty()) return fail(err, 1);
  return 0;
}

}  // namespace reuleaux::cli
