// reuleaux: the command-line program.
#include "args.hpp"
#include "batch.hpp"
#include "grasp_command.hpp"
#include "huge_pages.hpp"
#include "joints_command.hpp"
#include "kinematics_commands.hpp"
#include "progress.hpp"
#include "store_commands.hpp"
#include "symmetries_command.hpp"
#include "visibility_command.hpp"

#include <reuleaux/spatial/threads.hpp>
#include <reuleaux/report/format.hpp>
#include <reuleaux/io/file_types.hpp>
#include <reuleaux/report/html.hpp>
#include <reuleaux/report/report.hpp>
#include <reuleaux/store/store.hpp>

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <tuple>
#include <unistd.h>

using namespace reuleaux;

int main(int argc, char** argv) {
  cli::reexec_with_huge_pages(argv);
  CLI::App app{
      "reuleaux — which rigid motions a part's surface cannot resist.\n"
      "Finds the continuous symmetries (revolute, prismatic, helical, cylindrical, spherical, planar) of a mesh\n"
      "or point cloud: the motions frictionless fingers cannot stop and a camera cannot see.",
      "reuleaux"};
  app.set_version_flag("--version", std::string("reuleaux ") + REULEAUX_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Examples:\n  reuleaux analyze part.stl\n  reuleaux analyze --json scan.pcd bolt.obj\n"
      "  reuleaux batch meshes/ --out results.jsonl --csv summary.csv --jobs 2\n"
      "  reuleaux fk tests/data/ur5.urdf --q 0,-1.57,1.57,0,0,0\n"
      "  reuleaux ik tests/data/ur5.urdf --pose 0.4,0.1,0.3,0,1,0,0 --json\n"
      "  reuleaux joints bushing.stl pin.stl --chain hinge.json\n"
      "  reuleaux visibility box.stl --view 0,0,5 --plan 3\n"
      "  reuleaux symmetries bracket.stl && reuleaux bop models/ --out models_info.json\n"
      "  reuleaux batch scans/ --db results.sqlite && reuleaux query results.sqlite --where \"class = 'helical'\"\n\n"
      "Lengths are in the file's own units; angles in radians unless named in degrees.");

  pipeline::PipelineOptions analyze_options, batch_options;
  auto* analyze = app.add_subcommand("analyze", "Analyse files and print a report (or JSON with --json)");
  std::vector<std::string> files;
  bool json_out = false;
  analyze
      ->add_option(
          "FILE", files,
          "Mesh (stl obj ply off gltf glb 3mf dae …), CAD part (step stp iges igs: analysed on its exact faces) or point cloud (pcd ply xyz pwn txt)")
      ->required();
  analyze->add_flag("--json", json_out, "One JSON object per file and line (schema reuleaux/analysis-1)");
  int analyze_threads = 0;
  analyze->add_option("--threads", analyze_threads, "Threads for the parallel stages (normals, neighbour queries, the check; default: one per core)")
      ->check(CLI::NonNegativeNumber);
  cli::add_pipeline_options(analyze, analyze_options);
  analyze_options.group = true;
  cli::add_group_options(analyze, analyze_options, true);
  std::string patch_labels;
  analyze->add_option("--patch-labels", patch_labels,
                      "With --patches (implied): write the patch id of every face (one per line, in the order of the mesh's faces "
                      "as analysed) or point (one per line, in the order of the file's points, -1 for a point dropped at load) here; with several "
                      "files, OUT is a folder and gets <name>.labels.txt "
                      "per file");
  std::string patch_mesh;
  analyze->add_option("--patch-mesh", patch_mesh,
                      "With --patches (implied): write the part with one colour per patch here, as .ply (each face, or each point, with "
                      "red, green, blue and its patch id) or .obj (a group and material per patch, colours in a .mtl beside it), for "
                      "MeshLab or CloudCompare; with several files, OUT is a folder and gets <name>.patches.ply per file");
  std::string html_out;
  analyze->add_option(
      "--html", html_out,
      "Also write an HTML page of the part (a 3D view with its axes, motions and spectrum; opens offline in a "
      "browser) here; with several files, OUT is their index (an .html name; otherwise a folder that gets index.html) with one page per "
      "file beside it");
  analyze->footer(
      "Examples:\n  reuleaux analyze bolt.stl\n  reuleaux analyze bolt.stl --html bolt.html\n  reuleaux analyze --patches --patch-labels "
      "bolt.labels.txt bolt.stl\n  reuleaux analyze --json --tolerance 0.05 scan.xyz\n"
      "Exit status: 0 when every file was analysed, 1 when some could not be, 2 for usage errors.");

  auto* batch = app.add_subcommand("batch", "Analyse every supported file under folders, in parallel, as JSON lines");
  cli::BatchOptions bopt;
  batch->add_option("PATH", bopt.paths, "Files or folders (searched recursively)")->required();
  batch->add_option("--out", bopt.out, "Append one JSON line per file here as each finishes (default: standard output)");
  batch->add_option("--csv", bopt.csv, "Write a one-line-per-file CSV summary here at the end");
  batch->add_option("--jobs", bopt.jobs, "Files analysed at once (default: one per core)")->check(CLI::NonNegativeNumber);
  auto* resume = batch->add_flag("--resume", bopt.resume,
                                 "Skip files already in --out (or --db) with the same path, size and modification time, failed ones included");
  batch
      ->add_flag("--retry-failed", bopt.retry_failed,
                 "With --resume: analyse again the files whose earlier result failed "
                 "(crashed, timed out, unreadable); their new line supersedes the old")
      ->needs(resume);
  batch
      ->add_option("--timeout", bopt.limits.timeout_s,
                   "Seconds one file may take before its worker is stopped and the file reported "
                   "as timed out; 0: no limit")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer reserves terabytes of address space for its shadow: RLIMIT_AS cannot apply.
  bopt.limits.max_memory_mib = 0;
#else
  bopt.limits.max_memory_mib = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
#endif
  batch
      ->add_option("--max-memory", bopt.limits.max_memory_mib,
                   "MiB of address space one worker may use (RLIMIT_AS) before the file is "
                   "reported as over the memory limit; default: the machine's memory; 0: no limit")
      ->check(CLI::NonNegativeNumber);
  batch->add_option("--labels", bopt.labels, "Ground truth (labels.json) to compare the results with");
  batch
      ->add_option("--patch-labels", bopt.patch_labels,
                   "Write each file's patch labels (as analyze --patch-labels: one id per face, or per point of the file) to "
                   "DIR/<name>.labels.txt; implies --patches")
      ->type_name("DIR");
  batch->add_option("--html", bopt.html,
                    "Write an index page here (every file, sortable and filterable by class, grippable, margin, pitch) and each "
                    "part's own page beside it (a 3D view with its axes, motions and spectrum; they open offline)");
  batch->add_option("--db", bopt.db,
                    "Write each result into this store as it finishes: an SQLite file (created when missing; several processes of "
                    "one machine may write it at once) or a postgresql://user@host/database address. Files the store holds "
                    "already are not analysed again: same path, size and time, or the same content (SHA-256) under another name. "
                    "Without --out, no JSON lines go to standard output (reuleaux export writes them)");
  std::string shard;
  batch->add_option("--shard", shard,
                    "I/N: analyse only shard I (0 … N-1) of N, a split of the files by a hash of their path that is the same on "
                    "every machine (for job arrays: --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)");
  batch->add_flag("--quiet", bopt.quiet, "No progress on standard error");
  cli::add_pipeline_options(batch, batch_options);
  batch->add_flag("--group", batch_options.group,
                  "Also search each part's symmetry group up to details (the `group` field, as analyze and symmetries give it)");
  cli::add_group_options(batch, batch_options, false);
  batch->footer(
      "Each file is analysed in a worker process of its own: a file that crashes, hangs or runs out of memory is\n"
      "reported as failed (\"crashed: signal 11 (SIGSEGV)\", \"timed out after 900 s\") and the batch goes on.\n"
      "Examples:\n  reuleaux batch scans/ --out results.jsonl --csv summary.csv\n"
      "  reuleaux batch scans/ --out results.jsonl --resume   # after an interruption\n"
      "  reuleaux batch meshes/ --labels meshes/labels.json\n"
      "  reuleaux batch scans/ --db results.sqlite --shard 0/4   # then: reuleaux query results.sqlite --where …\n"
      "Exit status: 0 when all files succeeded, 1 when some failed, 2 for usage errors (disagreements with --labels are\nreported, not counted as "
      "failures).");

  cli::RobotOptions fk_opt, ik_opt;
  cli::add_fk(app, fk_opt);
  cli::add_ik(app, ik_opt);
  cli::GraspCommandOptions grasp_opt;
  cli::add_grasp(app, grasp_opt);
  cli::JointsCommandOptions joints_opt;
  cli::add_joints(app, joints_opt);
  cli::VisibilityCommandOptions visibility_opt;
  cli::add_visibility(app, visibility_opt);
  cli::StoreCommandOptions query_opt, export_opt, merge_opt;
  cli::add_store_commands(app, query_opt, export_opt, merge_opt);
  cli::SymmetriesCommandOptions symmetries_opt;
  cli::add_symmetries(app, symmetries_opt);
  cli::BopCommandOptions bop_opt;
  cli::add_bop(app, bop_opt);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  if (app.got_subcommand("fk")) return cli::run_fk(fk_opt);
  if (app.got_subcommand("ik")) return cli::run_ik(ik_opt);
  if (app.got_subcommand("grasp")) return cli::run_grasp(grasp_opt);
  if (app.got_subcommand("joints")) return cli::run_joints(joints_opt);
  if (app.got_subcommand("visibility")) return cli::run_visibility(visibility_opt);
  if (app.got_subcommand("query")) return cli::run_query(query_opt);
  if (app.got_subcommand("export")) return cli::run_export(export_opt);
  if (app.got_subcommand("merge")) return cli::run_merge(merge_opt);
  if (app.got_subcommand("symmetries")) return cli::run_symmetries(symmetries_opt);
  if (app.got_subcommand("bop")) return cli::run_bop(bop_opt);
  if (analyze->parsed()) {
    spatial::set_threads(analyze_threads);
    int status = 0;
    if (!patch_labels.empty() || !patch_mesh.empty()) analyze_options.patches = true;
    // With several files, --html OUT is their index with a page per file beside it, as batch
    // writes them: OUT itself when it names an .html file, else OUT/index.html.
    std::string index_path, page_dir;
    std::vector<nlohmann::json> index_rows;
    std::vector<std::string> index_pages;
    if (!html_out.empty() && files.size() > 1) {
      const std::string ext = io::extension_of(html_out);
      index_path = ext == "html" || ext == "htm" ? html_out : (std::filesystem::path(html_out) / "index.html").string();
      page_dir = std::filesystem::path(index_path).parent_path().string();
      if (page_dir.empty()) page_dir = ".";
      std::error_code ec;
      std::filesystem::create_directories(page_dir, ec);
      if (ec) {
        std::cerr << "reuleaux: " << page_dir << ": " << ec.message() << "\n";
        return 1;
      }
    }
    for (const auto& f : files) {
      pipeline::Result r;
      {
        cli::TerminalProgress progress(!json_out, f);
        r = pipeline::run_pipeline(f, analyze_options, progress.callback());
      }
      r.error = cli::with_flags(r.error);
      if (!patch_labels.empty() && r.ok()) {
        const std::string out = files.size() == 1 ? patch_labels : report::labels_path(patch_labels, f);
        if (const std::string err = report::write_patch_labels(out, r); !err.empty()) {
          std::cerr << "reuleaux: " << cli::with_flags(err) << "\n";
          status = 1;
        }
      }
      if (!patch_mesh.empty() && r.ok()) {
        const std::string out = files.size() == 1 ? patch_mesh : report::labels_path(patch_mesh, f, ".patches.ply");
        if (const std::string err = report::write_patch_mesh(out, r); !err.empty()) {
          std::cerr << "reuleaux: " << cli::with_flags(err) << "\n";
          status = 1;
        }
      }
      if (!html_out.empty()) {
        const std::string page = files.size() > 1 ? report::page_name(f) : std::string();
        const std::string out = files.size() > 1 ? (std::filesystem::path(page_dir) / page).string() : html_out;
        std::string err;
        if (r.part)
          err = report::write_part_page(out, r, nullptr, nullptr, "", files.size() > 1 ? std::filesystem::path(index_path).filename().string() : "");
        if (!err.empty()) {
          std::cerr << "reuleaux: " << err << "\n";
          status = 1;
        }
        if (files.size() > 1) index_rows.push_back(report::to_json(r)), index_pages.push_back(r.part && err.empty() ? page : std::string());
      }
      if (json_out)
        std::cout << report::json_line(report::to_json(r)) << "\n";
      else
        std::cout << report::to_text(r) << (files.size() > 1 ? "\n" : "");
      if (!r.ok()) {
        if (!json_out) std::cerr << "reuleaux: " << r.error << "\n";
        status = 1;
      }
    }
    if (!index_path.empty())
      if (const std::string err = report::write_file(index_path, report::index_page(index_rows, index_pages)); !err.empty()) {
        std::cerr << "reuleaux: " << err << "\n";
        status = 1;
      }
    return status;
  }
  if (bopt.resume && bopt.out.empty() && bopt.db.empty()) {
    std::cerr << "reuleaux batch: --resume needs --out FILE or --db STORE: without them there is no earlier run to resume\n";
    return 2;
  }
  if (!shard.empty()) try {
      std::tie(bopt.shard, bopt.shards) = store::parse_shard(shard);
    } catch (const std::invalid_argument& e) {
      std::cerr << "reuleaux batch: --" << e.what() << "\n";
      return 2;
    }
  return cli::run_batch(bopt, batch_options);
}
