#include "joints_command.hpp"
#include "args.hpp"

#include <reuleaux/report/format.hpp>
#include <reuleaux/report/report.hpp>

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
  c->add_option("--chain", o.chain, "Write the serial chain (JSON that `reuleaux fk` and `ik` read) here");
  c->add_option("--urdf", o.urdf, "Write a URDF of the parts as links and the joints between them here");
  c->add_option("--contact-distance", o.joints.contact_distance,
                "Faces closer than this to the other part, and facing it, are in contact (file units); default 0.5 % of the smaller "
                "part's RMS radius")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--tolerance", o.pipeline.analysis.classify.tolerance,
                "As for analyze: motions under this RMS angle (rad) are allowed by the contact")
      ->capture_default_str()
      ->check(CLI::Range(1e-9, 1.0));
  c->footer(
      "The joint's motions are the twists that every contact sample of both parts allows: the null space of the moment matrix\n"
      "of the contact surfaces, classified like a part (rigid when nothing moves). For 1-dof joints between closed parts the\n"
      "range is where the moving part does not sink into the other. Pairs that do not touch are not listed.\n"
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
    if (!write(o.chain, assembly::joints_chain_json(parts, joints, &left_out))) return 1;
    // A serial chain holds one path from the base: say what a tree's other branches lost.
    if (!left_out.empty()) {
      // A left-out joint between two parts of the chain closes a loop; one that reaches past it is
      // another branch of a tree.
      std::vector<bool> on_chain(parts.size(), false), out(joints.size(), false);
      on_chain[0] = true;
      for (std::size_t k : left_out) out[k] = true;
      for (std::size_t k = 0; k < joints.size(); ++k)
        if (!out[k] && !joints[k].interference) on_chain[std::size_t(joints[k].parent)] = on_chain[std::size_t(joints[k].child)] = true;
      std::string branches, loops;
      for (std::size_t k : left_out) {
        const std::string name = " " + std::to_string(joints[k].parent) + "–" + std::to_string(joints[k].child);
        (on_chain[std::size_t(joints[k].parent)] && on_chain[std::size_t(joints[k].child)] ? loops : branches) += name;
      }
      std::cerr << "reuleaux: " << o.chain << " is a serial chain from part 0; left out:";
      if (!branches.empty()) std::cerr << " the joints of other branches" << branches << " (--urdf writes every joint of a tree)";
      if (!loops.empty()) std::cerr << (branches.empty() ? "" : ";") << " the joints that close a loop" << loops;
      std::cerr << "\n";
    }
  }
  if (!o.urdf.empty() && !write(o.urdf, assembly::joints_urdf(parts, joints))) return 1;
  return 0;
}

}  // namespace reuleaux::cli
