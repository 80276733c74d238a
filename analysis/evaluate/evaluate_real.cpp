// Real third-party parts (issue #18): every labelled file under meshes/third_party and
// tests/data/third_party, ours beside a plain slippage script on the same loaded part (the moment
// matrix, a fixed 0.03 rad tolerance on sqrt(λ), the same subalgebra fits; no noise correction, no
// finite-motion check). A false symmetry (a symmetric class on a part that has none, or a class
// whose motions the part does not allow) is counted on its own: it tells a user that a grippable
// part cannot be held.
//
//   reuleaux_evaluate_real [ROOT]
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/symmetry/classify.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <string>

using namespace reuleaux;

namespace {

/// A class that claims a motion the truth does not allow (not insufficient, not a subgroup of it).
bool false_symmetry(const std::string& truth, const std::string& found) {
  const LowerPair f = lower_pair_named(found);
  return f != LowerPair::insufficient && !is_subgroup(f, lower_pair_named(truth));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : REULEAUX_SOURCE_DIR;
  struct Set {
    std::string labels, folder, prefix;
  };
  const Set sets[] = {{root + "/meshes/labels.json", root + "/meshes/", "third_party/"},
                      {root + "/tests/data/third_party/labels.json", root + "/tests/data/third_party/", ""}};
  std::printf("| file | kind | truth | reuleaux | plain slippage |\n|---|---|---|---|---|\n");
  int n = 0, ours_ok = 0, plain_ok = 0, ours_false = 0, plain_false = 0;
  for (const Set& set : sets) {
    std::ifstream in(set.labels);
    if (!in) continue;
    const nlohmann::json labels = nlohmann::json::parse(in);
    for (const auto& [key, label] : labels.items()) {
      if (key.rfind(set.prefix, 0) != 0 || !label.is_object() || !label.contains("class")) continue;
      const std::string truth = label["class"];
      pipeline::Part part;
      try {
        part = pipeline::load_part(set.folder + key);
      } catch (const std::exception& e) {
        std::printf("| %s | – | %s | error: %s | – |\n", key.c_str(), truth.c_str(), e.what());
        continue;
      }
      const std::string ours = to_string(pipeline::analyze_part(part).symmetry().pair);
      ClassifyOptions plain;
      plain.correct_noise = false;
      plain.noise_uncertainty = 0;
      const MomentMatrix m = part.kind == pipeline::PartKind::mesh ? moment_matrix(part.mesh) : moment_matrix(part.samples);
      const std::string base = to_string(classify(m, plain).symmetry.pair);
      ++n, ours_ok += ours == truth, plain_ok += base == truth;
      ours_false += false_symmetry(truth, ours), plain_false += false_symmetry(truth, base);
      auto mark = [&](const std::string& c) { return c == truth ? c : c + (false_symmetry(truth, c) ? " (**false**)" : " ✗"); };
      std::printf("| %s | %s | %s | %s | %s |\n", key.c_str(), pipeline::to_string(part.kind), truth.c_str(), mark(ours).c_str(), mark(base).c_str());
    }
  }
  std::printf("\n| | class right | false symmetries |\n|---|---|---|\n| reuleaux | %d/%d | %d |\n| plain slippage | %d/%d | %d |\n", ours_ok, n,
              ours_false, plain_ok, n, plain_false);
  return 0;
}
