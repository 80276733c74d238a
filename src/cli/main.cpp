// reuleaux: the command-line program.
#include "batch.hpp"
#include "format.hpp"
#include "grasp_command.hpp"
#include "kinematics_commands.hpp"
#include "report.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <unistd.h>

using namespace reuleaux;

namespace {

struct CommonOptions {
  std::string normals = "auto";
  double crease = 40;
  double tolerance = ClassifyOptions{}.tolerance;
  int neighbours = 0;
  bool no_check = false;
  std::uint64_t max_elements = io::LoadLimits{}.max_elements;
  std::uintmax_t max_bytes = io::LoadLimits{}.max_file_bytes;
};

void add_common(CLI::App* app, CommonOptions& o) {
  app->add_option("--tolerance", o.tolerance,
                  "A motion whose noise-corrected RMS angle sqrt(λ) between velocity and tangent plane is below this "
                  "is a symmetry, in radians")
      ->capture_default_str()
      ->check(CLI::Range(1e-9, 1.0));
  app->add_option("--normals", o.normals,
                  "auto | face | smooth (meshes) | given | estimate (point clouds). auto: crease-aware smooth "
                  "normals for meshes, the file's normals for clouds that have them, else estimated")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "face", "smooth", "given", "estimate"}));
  app->add_option("--crease-angle", o.crease,
                  "Smooth mesh normals are not averaged across edges whose faces meet at more than this, in degrees")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 180.0));
  app->add_option("--neighbours", o.neighbours, "Neighbours per normal estimate for point clouds; 0 chooses from the cloud's density and noise")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->add_flag("--no-check", o.no_check, "Skip the finite-motion check of claimed symmetries");
  app->add_option("--max-elements", o.max_elements, "Refuse files that declare more vertices, faces or points than this")
      ->capture_default_str();
  app->add_option("--max-bytes", o.max_bytes, "Refuse files larger than this many bytes")->capture_default_str();
}

void to_options(const CommonOptions& o, io::PartOptions& p, AnalysisOptions& a) {
  p.normals = *io::parse_normal_mode(o.normals);
  p.crease_angle_deg = o.crease;
  p.estimation.neighbours = o.neighbours;
  p.limits.max_elements = o.max_elements;
  p.limits.max_file_bytes = o.max_bytes;
  a.classify.tolerance = o.tolerance;
  a.check.enabled = !o.no_check;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"reuleaux — which rigid motions a part's surface cannot resist.\n"
               "Finds the continuous symmetries (revolute, prismatic, helical, cylindrical, spherical, planar) of a mesh\n"
               "or point cloud: the motions frictionless fingers cannot stop and a camera cannot see.",
               "reuleaux"};
  app.set_version_flag("--version", std::string("reuleaux ") + REULEAUX_VERSION);
  app.require_subcommand(1);
  app.footer("Examples:\n  reuleaux analyze part.stl\n  reuleaux analyze --json scan.pcd bolt.obj\n"
             "  reuleaux batch meshes/ --out results.jsonl --csv summary.csv --jobs 2\n"
             "  reuleaux fk tests/data/ur5.urdf --q 0,-1.57,1.57,0,0,0\n"
             "  reuleaux ik tests/data/ur5.urdf --pose 0.4,0.1,0.3,0,1,0,0 --json\n\n"
             "Lengths are in the file's own units; angles in radians unless named in degrees.");

  CommonOptions common_a, common_b;
  auto* analyze = app.add_subcommand("analyze", "Analyse files and print a report (or JSON with --json)");
  std::vector<std::string> files;
  bool json_out = false;
  analyze->add_option("FILE", files, "Mesh (stl obj ply off gltf glb 3mf dae …) or point cloud (pcd ply xyz pwn txt)")->required();
  analyze->add_flag("--json", json_out, "One JSON object per file and line (schema reuleaux/analysis-1)");
  add_common(analyze, common_a);
  analyze->footer("Examples:\n  reuleaux analyze bolt.stl\n  reuleaux analyze --json --tolerance 0.05 scan.xyz\n"
                  "Exit status: 0 when every file was analysed, 1 when some could not be, 2 for usage errors.");

  auto* batch = app.add_subcommand("batch", "Analyse every supported file under folders, in parallel, as JSON lines");
  cli::BatchOptions bopt;
  batch->add_option("PATH", bopt.paths, "Files or folders (searched recursively)")->required();
  batch->add_option("--out", bopt.out, "Append one JSON line per file here as each finishes (default: standard output)");
  batch->add_option("--csv", bopt.csv, "Write a one-line-per-file CSV summary here at the end");
  batch->add_option("--jobs", bopt.jobs, "Files analysed at once (default: one per core)")->check(CLI::NonNegativeNumber);
  batch->add_flag("--resume", bopt.resume,
                  "Skip files already in --out with the same path, size and modification time, failed ones included");
  batch->add_flag("--retry-failed", bopt.retry_failed, "With --resume: analyse again the files whose earlier result failed "
                                                       "(crashed, timed out, unreadable); their new line supersedes the old");
  batch->add_option("--timeout", bopt.limits.timeout_s, "Seconds one file may take before its worker is stopped and the file reported "
                                                        "as timed out; 0: no limit")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  bopt.limits.max_memory_mib = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
  batch->add_option("--max-memory", bopt.limits.max_memory_mib, "MiB of address space one worker may use (RLIMIT_AS) before the file is "
                                                                "reported as over the memory limit; default: the machine's memory; 0: no limit")
      ->check(CLI::NonNegativeNumber);
  batch->add_option("--labels", bopt.labels, "Ground truth (labels.json) to compare the results with");
  batch->add_flag("--quiet", bopt.quiet, "No progress on standard error");
  add_common(batch, common_b);
  batch->footer("Each file is analysed in a worker process of its own: a file that crashes, hangs or runs out of memory is\n"
                "reported as failed (\"crashed: signal 11 (SIGSEGV)\", \"timed out after 900 s\") and the batch goes on.\n"
                "Examples:\n  reuleaux batch scans/ --out results.jsonl --csv summary.csv\n"
                "  reuleaux batch scans/ --out results.jsonl --resume   # after an interruption\n"
                "  reuleaux batch meshes/ --labels meshes/labels.json\n"
                "Exit status: 0 when all files succeeded, 1 when some failed, 2 for usage errors (disagreements with --labels are\nreported, not counted as failures).");

  cli::RobotOptions fk_opt, ik_opt;
  cli::add_fk(app, fk_opt);
  cli::add_ik(app, ik_opt);
  cli::GraspCommandOptions grasp_opt;
  cli::add_grasp(app, grasp_opt);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  if (app.got_subcommand("fk")) return cli::run_fk(fk_opt);
  if (app.got_subcommand("ik")) return cli::run_ik(ik_opt);
  if (app.got_subcommand("grasp")) return cli::run_grasp(grasp_opt);
  io::PartOptions popt;
  AnalysisOptions aopt;
  if (analyze->parsed()) {
    to_options(common_a, popt, aopt);
    int status = 0;
    for (const auto& f : files) {
      const cli::Result r = cli::run_file(f, popt, aopt);
      if (json_out) std::cout << cli::json_line(cli::to_json(r)) << "\n";
      else std::cout << cli::to_text(r) << (files.size() > 1 ? "\n" : "");
      if (!r.ok()) {
        if (!json_out) std::cerr << "reuleaux: " << r.error << "\n";
        status = 1;
      }
    }
    return status;
  }
  to_options(common_b, popt, aopt);
  return cli::run_batch(bopt, popt, aopt);
}
