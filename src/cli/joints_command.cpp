#include "joints_command.hpp"
#include "args.hpp"

#include <reuleaux/report/format.hpp>
#include <reuleaux/report/html.hpp>
#include <reuleaux/report/report.hpp>

#include <algorithm>
#include <fstream>
#include <iostream>

namespace reuleaux::cli {

void add_joints(CLI::App& app, JointsCommandOptions& o) {
  auto* c = app.add_subcommand("joints", "Which lower pair touching parts form (from their mating surfaces), its range, and the chain");
  c->add_option("PART", o.files,
                "Meshes, one rigid part each, all in one common frame; a scene file (glTF, COLLADA, 3MF, …) gives each node that "
                "holds meshes as a part, an OBJ each of its groups or objects, a STEP or IGES assembly each instance of its product "
                "structure (named and placed). "
                "Two parts or more; the first is the base")
      ->required();
  add_cad_options(c, o.pipeline.load);
  c->add_flag("--split-bodies", o.split_bodies,
              "Each file's connected bodies are parts of their own (an assembly exported as one STL or PLY); OBJ groups and objects, "
              "scene nodes and STEP instances are parts without it");
  c->add_flag("--json", o.json, "JSON (schema reuleaux/joints-1)");
  c->add_option("--chain", o.chain,
                "Write the serial chain (JSON that `reuleaux fk` and `ik` read) here: from the base part along each part's first joint, "
                "or to --tip; the joints it leaves out (other branches, joints closing a loop) are named on stderr");
  c->add_option("--base", o.path.base, "The chain's base part (index as listed, from 0)")->capture_default_str()->check(CLI::NonNegativeNumber);
  c->add_option("--tip", o.path.tip, "The chain's tip part (index as listed): the chain runs through the joints from the base to it")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--urdf", o.urdf,
                "Write a URDF of the parts as links and every joint of the tree from part 0 here (a loop's closing joint is named "
                "in its comment); a part that is not an STL or COLLADA file of its own (a STEP instance, an OBJ group, a split "
                "body) gets its mesh written beside it as URDF-NAME_partN.stl");
  c->add_option("--html", o.html,
                "Also write the joints page here: the parts in their colours, each joint's axis or plane, a play button per "
                "factor moving the child part over its range, and the table of contact areas, clearances and ranges (opens "
                "offline in a browser)");
  c->add_option("--contact-distance", o.joints.contact_distance,
                "Faces closer than this to the other part, and facing it, are in contact (file units); default: found from the "
                "data, the gap of the largest constant-gap area within 5 % of the smaller part's RMS radius (a fit with its "
                "clearance), parts with no such area being apart")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--tolerance", o.pipeline.analysis.classify.tolerance,
                "As for analyze: motions under this RMS angle (rad) are allowed by the contact")
      ->capture_default_str()
      ->check(CLI::Range(1e-9, 1.0));
  c->footer(
      "The joint's motions are the twists that every contact sample of both parts allows: the null space of the moment matrix\n"
      "of the contact surfaces, classified like a part (rigid when nothing moves). For a joint between closed parts the\n"
      "range of each of its 1-dof factors is where the moving part does not sink into the other (leaving the contact is not\n"
      "a stop). Pairs that do not touch are not listed; a loop of joints is listed with the joint that closes it.\n"
      "Example:\n  reuleaux joints bushing.stl pin.stl --chain hinge.json && reuleaux fk hinge.json --q 0.5\n"
      "Exit status: 0 done, 1 a part could not be read, 2 usage error.");
}

int run_joints(const JointsCommandOptions& o) {
  std::vector<pipeline::Part> parts;
  try {
    parts = assembly::load_assembly(o.files, o.pipeline.load, o.split_bodies);
  } catch (const std::invalid_argument& e) {
    std::cerr << "reuleaux: " << with_flags(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    if (o.json) std::cout << report::json_line({{"schema", "reuleaux/joints-1"}, {"ok", false}, {"error", e.what()}}) << "\n";
    std::cerr << "reuleaux: " << with_flags(e.what()) << "\n";
    return 1;
  }
  const auto joints = assembly::find_joints(parts, o.pipeline.analysis.classify, o.joints);
  if (o.json)
    std::cout << report::json_line(report::joints_json(parts, joints)) << "\n";
  else
    std::cout << with_flags(report::joints_text(parts, joints));
  auto write = [](const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    if (!out) {
      std::cerr << "reuleaux: " << path << ": cannot write\n";
      return false;
    }
    return true;
  };
  if (!o.chain.empty()) {
    std::vector<std::size_t> left_out;
    std::string text;
    try {
      text = assembly::joints_chain_json(parts, joints, &left_out, o.path);
    } catch (const std::invalid_argument& e) {
      std::cerr << "reuleaux: --chain: " << e.what() << "\n";
      return 2;
    }
    if (!write(o.chain, text)) return 1;
    // A serial chain holds one path from the base: say what the tree's other branches and the
    // loops' closing joints lost.
    if (!left_out.empty()) {
      const assembly::JointGraph g = assembly::joint_graph(parts.size(), joints, o.path.base);
      std::string branches, loops;
      for (std::size_t k : left_out) {
        const bool closes = std::any_of(g.loops.begin(), g.loops.end(), [&](const assembly::JointLoop& l) { return l.closing == k; });
        (closes ? loops : branches) += " " + std::to_string(joints[k].parent) + "–" + std::to_string(joints[k].child);
      }
      std::cerr << "reuleaux: " << o.chain << " is a serial chain from part " << o.path.base << "; left out:";
      if (!branches.empty()) std::cerr << " the joints of other branches" << branches << " (--tip chooses the path; --urdf writes the whole tree)";
      if (!loops.empty()) std::cerr << (branches.empty() ? "" : ";") << " the joints that close a loop" << loops;
      std::cerr << "\n";
    }
  }
  if (!o.html.empty() && !write(o.html, report::joints_page(parts, report::joints_json(parts, joints)))) return 1;
  if (!o.urdf.empty()) {
    try {
      if (!write(o.urdf, assembly::joints_urdf(parts, joints, assembly::urdf_meshes(parts, o.urdf)))) return 1;
    } catch (const std::exception& e) {
      std::cerr << "reuleaux: " << e.what() << "\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace reuleaux::cli
