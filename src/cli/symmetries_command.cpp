#include "symmetries_command.hpp"
#include "args.hpp"
#include "progress.hpp"

#include <reuleaux/report/format.hpp>
#include <reuleaux/report/group_report.hpp>
#include <reuleaux/report/html.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>

namespace reuleaux::cli {

void add_symmetries(CLI::App& app, SymmetriesCommandOptions& o) {
  auto* c = app.add_subcommand("symmetries", "The part's symmetry group up to details: continuous and discrete, each with its deviation");
  c->add_option("FILE", o.files, "Meshes or point clouds, as for analyze")->required();
  c->add_flag("--json", o.json, "One JSON object per file and line (schema reuleaux/symmetries-1)");
  c->add_option("--html", o.html, "Also write the part's HTML page (its axes drawn, each element played) here (one file only)");
  o.pipeline.group = true;
  add_pipeline_options(c, o.pipeline, false);
  add_patch_options(c, o.pipeline);
  add_group_options(c, o.pipeline, false);
  c->footer(
      "With --patches the patches' axes join the search and each breaking region names the patch that holds it.\n"
      "The group: the continuous pair (as analyze names it) and the finite group of proper rotations beside it\n"
      "(C_N, D_N, T, O, I; C∞/D∞ for bodies of revolution), mirrors and rotoreflections apart as `improper`. Each\n"
      "element is kept only when 99 % of the surface, moved by it, lands within --max-deviation of the surface\n"
      "(a fraction of the diameter); the regions it moves farther than the rest are named: what breaks it.\n"
      "Examples:\n  reuleaux symmetries bracket.stl\n  reuleaux symmetries --json --max-deviation 0.002 gear.ply\n"
      "Exit status: 0 when every file was analysed, 1 when some could not be, 2 for usage errors.");
}

int run_symmetries(const SymmetriesCommandOptions& o) {
  if (!o.html.empty() && o.files.size() > 1) {
    std::cerr << "reuleaux symmetries: --html takes one file (use analyze --html for several)\n";
    return 2;
  }
  int status = 0;
  for (const std::string& f : o.files) {
    pipeline::Result r;
    {
      TerminalProgress progress(!o.json, f);
      r = pipeline::run_pipeline(f, o.pipeline, progress.callback());
    }
    r.error = with_flags(r.error);
    if (o.json)
      std::cout << report::json_line(report::symmetries_json(r)) << "\n";
    else
      std::cout << report::symmetries_text(r) << (o.files.size() > 1 ? "\n" : "");
    if (!r.ok()) {
      if (!o.json) std::cerr << "reuleaux: " << r.error << "\n";
      status = 1;
    } else if (!o.html.empty()) {
      if (const std::string err = report::write_part_page(o.html, r); !err.empty()) {
        std::cerr << "reuleaux: " << err << "\n";
        status = 1;
      }
    }
  }
  return status;
}

void add_bop(CLI::App& app, BopCommandOptions& o) {
  auto* c = app.add_subcommand("bop", "BOP's models_info.json (diameter, bounding box, continuous and discrete symmetries) for a folder of models");
  c->add_option("MODELS_DIR", o.models, "Folder of obj_NNNNNN.{ply,stl,obj,off} models (BOP's layout)")->required()->check(CLI::ExistingDirectory);
  c->add_option("--out", o.out, "Write models_info.json here")->required();
  c->add_flag("--quiet", o.quiet, "No progress line per object on standard error");
  o.pipeline.group = true;
  add_pipeline_options(c, o.pipeline, false);
  add_group_options(c, o.pipeline, false);
  c->footer(
      "Keys are the object ids as strings (\"1\" for obj_000001), as bop_toolkit reads them; transforms are row-major 4×4\n"
      "in the models' units. For an object with a continuous rotation, symmetries_discrete lists only the elements it\n"
      "does not generate (a flip across the axis). A model that cannot be read gets an \"error\" entry; the others are kept.\n"
      "Example:\n  reuleaux bop models/ --out models_info.json\n"
      "Exit status: 0 when every model was analysed, 1 when some could not be (or the output cannot be written), 2 usage errors.");
}

int run_bop(const BopCommandOptions& o) {
  const std::regex name(R"(obj_(\d+)\.(ply|stl|obj|off))", std::regex::icase);
  std::map<long, std::string> models;  // by id: numeric order
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(o.models, ec)) {
    std::smatch m;
    const std::string file = entry.path().filename().string();
    if (entry.is_regular_file(ec) && std::regex_match(file, m, name)) models.emplace(std::stol(m[1].str()), entry.path().string());
  }
  if (ec) {
    std::cerr << "reuleaux bop: " << o.models << ": " << ec.message() << "\n";
    return 1;
  }
  if (models.empty()) {
    std::cerr << "reuleaux bop: " << o.models << ": no obj_NNNNNN.{ply,stl,obj,off} models\n";
    return 1;
  }
  std::string text = "{\n";
  int status = 0;
  std::size_t done = 0;
  for (const auto& [id, path] : models) {
    pipeline::Result r = pipeline::run_pipeline(path, o.pipeline);
    r.error = with_flags(r.error);
    if (!r.ok()) status = 1;
    const nlohmann::json info = report::bop_model_info(r);
    text += "  \"" + std::to_string(id) + "\": " + report::json_line(info) + (++done < models.size() ? ",\n" : "\n");
    if (!o.quiet) {
      std::cerr << "[" << done << "/" << models.size() << "] " << path << ": ";
      if (r.ok())
        std::cerr << r.group->name << ", " << r.group->elements.size() << " discrete, diameter " << report::fmt("%.6g", r.group->diameter) << " ("
                  << report::fmt("%.0f", r.timing.load + r.timing.normals + r.timing.analysis + r.timing.group) << " ms)\n";
      else
        std::cerr << "error: " << r.error << "\n";
    }
  }
  text += "}\n";
  // Written whole to a temporary beside the target, then renamed: an interrupted run leaves the old file.
  const std::string tmp = o.out + ".part";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) {
      std::cerr << "reuleaux bop: " << o.out << ": cannot write\n";
      std::filesystem::remove(tmp, ec);
      return 1;
    }
  }
  std::filesystem::rename(tmp, o.out, ec);
  if (ec) {
    std::cerr << "reuleaux bop: " << o.out << ": " << ec.message() << "\n";
    return 1;
  }
  return status;
}

}  // namespace reuleaux::cli
