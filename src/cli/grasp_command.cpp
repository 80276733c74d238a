#include "grasp_command.hpp"

#include <reuleaux/grasp.hpp>
#include <reuleaux/io/part.hpp>

#include <nlohmann/json.hpp>

#include <iostream>

namespace reuleaux::cli {

void add_grasp(CLI::App& app, GraspCommandOptions& o) {
  auto* c = app.add_subcommand("grasp", "A 7-finger frictionless grasp of a closed mesh, certified by form closure, with its quality");
  c->add_option("FILE", o.file, "Closed mesh (any format analyze reads)")->required();
  c->add_option("--fingers", o.fingers, "Number of fingers (7: the 6-simplex case)")->capture_default_str()->check(CLI::IsMember({7}));
  c->add_option("--candidates", o.candidates, "Surface points tried as contacts")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--min-distance", o.min_distance, "Least distance between fingers, file units")->capture_default_str();
  c->add_flag("--json", o.json, "Print JSON");
  c->footer("ε is the Ferrari–Canny quality: the radius of the largest ball about the origin inside the convex hull of the\n"
            "contact wrenches, torques divided by the part's RMS radius (reported). A part with a continuous symmetry has no\n"
            "grasp: its symmetry twist is reported instead.\nExit status: 0 grasp found, 1 none, 2 usage or input error.\n"
            "Example:\n  reuleaux grasp meshes/generated/box.stl --json");
}

int run_grasp(const GraspCommandOptions& o) {
  try {
    const io::Part part = io::load_part(o.file);
    if (part.kind != "mesh") throw std::runtime_error(o.file + ": grasp synthesis needs a mesh");
    const Analysis a = io::analyze_part(part);
    GraspOptions opt;
    opt.fingers = o.fingers;
    opt.candidates = o.candidates;
    opt.min_distance = o.min_distance;
    const Grasp g = synthesise_grasp(part.mesh, a.symmetry(), a.moments.frame.scale, opt);
    if (o.json) {
      nlohmann::json contacts = nlohmann::json::array();
      for (const Contact& c : g.contacts)
        contacts.push_back({{"point", {c.point.x(), c.point.y(), c.point.z()}}, {"normal", {c.normal.x(), c.normal.y(), c.normal.z()}}, {"face", c.face}});
      nlohmann::json j = {{"file", o.file},
                          {"found", g.found},
                          {"reason", g.reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(g.reason)},
                          {"symmetry", to_string(a.symmetry().pair)},
                          {"contacts", contacts},
                          {"epsilon", g.quality.epsilon},
                          {"torque_scale", g.torque_scale},
                          {"form_closure", g.quality.form_closure},
                          {"multipliers", std::vector<double>(g.quality.multipliers.data(), g.quality.multipliers.data() + g.quality.multipliers.size())},
                          {"best_random_epsilon", g.best_random_epsilon}};
      std::cout << j.dump() << "\n";
    } else if (g.found) {
      std::cout << o.file << ": form closure with 7 frictionless fingers, ε = " << g.quality.epsilon << " (torques / " << g.torque_scale
                << "; best random set " << g.best_random_epsilon << ")\n";
      for (const Contact& c : g.contacts)
        std::cout << "  finger at (" << c.point.transpose() << ") pushing along (" << c.normal.transpose() << "), face " << c.face << "\n";
      std::cout << "  certificate: the wrenches combine to zero with weights " << g.quality.multipliers.transpose() << " (all > 0)\n";
    } else {
      std::cout << o.file << ": no grasp — " << g.reason << "\n";
    }
    return g.found ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "reuleaux grasp: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace reuleaux::cli
