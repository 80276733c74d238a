// The reuleaux program end to end: exit codes, JSON validity and fields, a failing file inside
// a batch, and resuming an interrupted batch.
#include <catch2/catch.hpp>

#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/visibility/visibility.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "cli_support.hpp"
#include "support.hpp"
#include "../../src/cli/huge_pages.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <random>
#include <set>
#include <sys/time.h>
#include <sys/wait.h>

namespace fs = std::filesystem;
using nlohmann::json;
using reuleaux::test::slurp;
using namespace reuleaux::test::cli;

TEST_CASE("cli: --help, --version and usage errors", "[cli]") {
  CHECK(run("--help").status == 0);
  CHECK(run("--help").out.find("analyze") != std::string::npos);
  CHECK(run("analyze --help").out.find("Examples") != std::string::npos);
  CHECK(run("batch --help").out.find("--resume") != std::string::npos);
  CHECK(run("--version").out.find("reuleaux 0.") == 0);
  CHECK(run("").status == 2);
  CHECK(run("frobnicate").status == 2);
  CHECK(run("analyze").status == 2);
  CHECK(run("analyze x.stl --tolerance -1").status == 2);
  CHECK(run("analyze x.stl --normals sideways").status == 2);
}

TEST_CASE("cli: analyze --json prints the schema's fields, and failures still print an object", "[cli]") {
  const fs::path d = sample_folder("analyze");
  const Run r = run("analyze --json " + (d / "torus.stl").string() + " " + (d / "missing.stl").string());
  CHECK(r.status == 1);
  const auto lines = json_lines(r.out);
  REQUIRE(lines.size() == 2);
  const json& ok = lines[0];
  CHECK(ok["schema"] == "reuleaux/analysis-1");
  CHECK(ok["ok"] == true);
  CHECK(ok["error"].is_null());
  CHECK(ok["input"]["kind"] == "mesh");
  CHECK(ok["input"]["format"] == "stl");
  CHECK(ok["input"]["normals"] == "smooth");
  CHECK(ok["frame"]["centroid"].size() == 3);
  CHECK(ok["spectrum"].size() == 6);
  CHECK(ok["symmetry"]["class"] == "revolute");
  CHECK(ok["symmetry"]["dof"] == 1);
  CHECK(std::abs(std::abs(ok["symmetry"]["axis"]["direction"][2].get<double>()) - 1) < 1e-6);
  CHECK(ok["grippable"] == false);
  CHECK(ok["invisible_motions"].size() == 1);
  CHECK(ok["invisible_motions"][0]["kind"] == "rotation");
  CHECK(ok["weak_motions"].size() == 5);
  CHECK(ok["check"]["ran"] == true);
  for (const char* k : {"load", "normals", "analysis"}) CHECK(ok["timing_ms"][k].is_number());
  const json& bad = lines[1];
  CHECK(bad["ok"] == false);
  CHECK(bad["error"].get<std::string>().find("no such file") != std::string::npos);
  // The readable report says the class in words and the motion in plain language.
  const Run text = run("analyze " + (d / "torus.stl").string());
  CHECK(text.status == 0);
  CHECK(text.out.find("surface of revolution") != std::string::npos);
  CHECK(text.out.find("rotation about the axis through") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("cli: batch records a failing file and goes on, with --csv and the summary", "[cli]") {
  const fs::path d = sample_folder("batch");
  const fs::path out = d / "results.jsonl", csv = d / "summary.csv";
  const Run r = run("batch " + d.string() + " --out " + out.string() + " --csv " + csv.string() + " --jobs 2");
  CHECK(r.status == 1);  // one file failed
  const auto lines = json_lines(slurp(out));
  REQUIRE(lines.size() == 4);  // notes.md is not a part
  std::map<std::string, json> by_name;
  for (const auto& j : lines) by_name[fs::path(j["file"].get<std::string>()).filename().string()] = j;
  CHECK(by_name["torus.stl"]["symmetry"]["class"] == "revolute");
  CHECK(by_name["box.obj"]["symmetry"]["class"] == "none");
  CHECK(by_name["tube.off"]["symmetry"]["class"] == "cylindrical");
  CHECK(by_name["broken.stl"]["ok"] == false);
  const std::string table = slurp(csv);
  CHECK(std::count(table.begin(), table.end(), '\n') == 5);
  // All good files: exit 0.
  fs::remove(d / "sub" / "broken.stl");
  CHECK(run("batch " + d.string() + " --out " + out.string() + " --quiet").status == 0);
  fs::remove_all(d);
}

TEST_CASE("cli: resume after an interrupted batch gives every file exactly once", "[cli]") {
  const fs::path d = sample_folder("resume");
  const fs::path out = d / "results.jsonl";
  REQUIRE(run("batch " + d.string() + " --out " + out.string() + " --jobs 1 --quiet").status == 1);
  // Simulate an interruption: keep the first line whole and half of the second.
  const std::string full = slurp(out);
  const std::size_t first = full.find('\n') + 1;
  const std::size_t second = full.find('\n', first);
  std::ofstream(out, std::ios::binary | std::ios::trunc) << full.substr(0, first + (second - first) / 2);
  const Run r = run("batch " + d.string() + " --out " + out.string() + " --resume --quiet");
  CHECK(r.status == 1);  // the broken file is still broken
  const auto lines = json_lines(slurp(out));
  std::multiset<std::string> files;
  for (const auto& j : lines) files.insert(j["file"].get<std::string>());
  CHECK(lines.size() == 4);
  for (const auto& f : files) CHECK(files.count(f) == 1);
  // A second resume with nothing to do leaves the file as it is.
  const std::string before = slurp(out);
  run("batch " + d.string() + " --out " + out.string() + " --resume --quiet");
  CHECK(slurp(out) == before);
  fs::remove_all(d);
}

TEST_CASE("cli: batch isolates crashes, aborts, hangs and runaway memory, and --resume finishes", "[cli][isolation]") {
  const fs::path d = sample_folder("isolation");
  for (const char* name : {"crash-me.obj", "abort-me.obj", "hang-me.obj", "alloc-me.obj"}) fs::copy_file(d / "box.obj", d / name);
  const fs::path out = d / "results.jsonl";
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer's shadow memory rules out an address-space limit, so the memory case is
  // skipped, and its own handler turns the SIGSEGV into an exit.
  const bool memory_limit = false;
#else
  const bool memory_limit = true;
#endif
  // The workers' test hook (src/cli/workers.hpp): these names fault on purpose.
  setenv("REULEAUX_FAULT_INJECTION",
         memory_limit ? "segv:crash-me,abort:abort-me,hang:hang-me,alloc:alloc-me" : "segv:crash-me,abort:abort-me,hang:hang-me", 1);
  const std::string args =
      "batch " + d.string() + " --out " + out.string() + " --timeout 5 --jobs 2 --quiet" + (memory_limit ? " --max-memory 400" : " --max-memory 0");
  const Run r = run(args);
  CHECK(r.status == 1);
  const auto lines = json_lines(slurp(out));
  REQUIRE(lines.size() == 8);  // the four good files (one broken) and the four faulty ones
  std::map<std::string, json> by_name;
  for (const auto& j : lines) by_name[fs::path(j["file"].get<std::string>()).filename().string()] = j;
  auto error = [&](const char* name) { return by_name[name].value("error", std::string()); };
  if (memory_limit) {
    CHECK(error("crash-me.obj").find("crashed: signal 11 (SIGSEGV)") != std::string::npos);
  } else {  // AddressSanitizer catches the SIGSEGV itself, reports it and exits
    CHECK(error("crash-me.obj").find("the worker ended without a result") != std::string::npos);
  }
  CHECK(error("abort-me.obj").find("crashed: signal 6 (SIGABRT)") != std::string::npos);
  CHECK(error("hang-me.obj").find("timed out after 5 s") != std::string::npos);
  if (memory_limit) CHECK(error("alloc-me.obj").find("over the memory limit") != std::string::npos);
  CHECK(by_name["box.obj"]["ok"] == true);  // its twin in a crashing worker changed nothing
  CHECK(by_name["torus.stl"]["symmetry"]["class"] == "revolute");
  for (const char* name : {"crash-me.obj", "abort-me.obj", "hang-me.obj", "alloc-me.obj"}) {
    if (!memory_limit && std::string(name) == "alloc-me.obj") continue;
    CHECK(by_name[name].contains("file_size"));  // so that --resume recognises the file
    CHECK(by_name[name]["ok"] == false);
  }
  // Resume: nothing is retried, nothing added, and it finishes.
  const std::string before = slurp(out);
  CHECK(run(args + " --resume").status == 1);
  CHECK(slurp(out) == before);
  // --retry-failed takes the failed ones again: with the hook gone they succeed (the broken file
  // stays broken), and the summary counts each file once.
  unsetenv("REULEAUX_FAULT_INJECTION");
  CHECK(run(args + " --resume --retry-failed").status == 1);
  const auto after = json_lines(slurp(out));
  CHECK(after.size() == 8 + (memory_limit ? 5 : 4));
  std::map<std::string, json> last;
  for (const auto& j : after) last[fs::path(j["file"].get<std::string>()).filename().string()] = j;
  for (const char* name : {"crash-me.obj", "abort-me.obj", "hang-me.obj", "alloc-me.obj"}) CHECK(last[name]["ok"] == true);
  fs::remove_all(d);
}

TEST_CASE("cli: non-UTF-8 file names and content give valid JSON, and the name survives in file_bytes", "[cli]") {
  const fs::path d = sample_folder("utf8");
  const std::string latin1 = (d / "caf\xe9.obj").string(), bad = (d / "bad\xff.xyz").string();
  fs::copy_file(d / "box.obj", latin1);
  std::ofstream(bad, std::ios::binary) << "1 2 3\n4 5 caf\xe9\n";
  const Run r = run("analyze --json " + latin1 + " " + bad);
  CHECK(r.status == 1);
  const auto lines = json_lines(r.out);  // throws if any line is not valid JSON
  REQUIRE(lines.size() == 2);
  CHECK(lines[0]["ok"] == true);
  CHECK(lines[0]["file_bytes"] == (d.string() + "/caf%E9.obj"));
  CHECK(lines[1]["ok"] == false);
  CHECK(lines[1]["error"].get<std::string>().find("line 2: not a number") != std::string::npos);
  // batch resumes by the exact bytes of the name.
  const fs::path out = d / "r.jsonl";
  run("batch " + d.string() + " --out " + out.string() + " --quiet");
  const std::string before = slurp(out);
  run("batch " + d.string() + " --out " + out.string() + " --quiet --resume");
  CHECK(slurp(out) == before);
  fs::remove_all(d);
}

TEST_CASE("cli: file_mtime is the file's modification time in Unix seconds", "[cli]") {
  const fs::path d = sample_folder("mtime");
  const std::string f = (d / "box.obj").string();
  const timeval times[2] = {{1700000000, 0}, {1700000123, 0}};  // access, modification
  REQUIRE(utimes(f.c_str(), times) == 0);
  const json j = json::parse(run("analyze --json " + f).out);
  CHECK(j["file_mtime"] == 1700000123);
  CHECK(j["file_size"] == fs::file_size(f));
  fs::remove_all(d);
}

TEST_CASE("cli: the crash corpus gets one clean line per file, in analyze and in batch", "[cli][corpus]") {
  const fs::path corpus = fs::path(REULEAUX_SOURCE_DIR) / "tests" / "data" / "crashers";
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(corpus)) {
    if (e.path().extension() == ".md") continue;
    ++files;
    INFO(e.path());
    const Run r = run("analyze --json " + e.path().string());
    CHECK((r.status == 0 || r.status == 1));
    const auto lines = json_lines(r.out);
    REQUIRE(lines.size() == 1);
    if (r.status == 1) {
      const std::string error = lines[0]["error"].get<std::string>();
      CHECK(error.rfind(e.path().string() + ": ", 0) == 0);
      CHECK(error.find('\n') == std::string::npos);
    }
  }
  CHECK(files >= 8);
  const fs::path out = fs::temp_directory_path() / ("reuleaux_corpus_" + std::to_string(::getpid()) + ".jsonl");
  const Run b = run("batch " + corpus.string() + " --out " + out.string() + " --quiet");
  CHECK((b.status == 0 || b.status == 1));
  CHECK(json_lines(slurp(out)).size() == files);
  const std::string before = slurp(out);
  run("batch " + corpus.string() + " --out " + out.string() + " --quiet --resume");
  CHECK(slurp(out) == before);
  fs::remove(out);
}

TEST_CASE("the program executes itself again for huge pages only for a folder or 1 MiB of files", "[cli]") {
  // The second start costs more than a small input's whole analysis (cli/huge_pages.hpp).
  const fs::path dir = fs::temp_directory_path() / ("reuleaux_huge_pages_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto file_of = [&](const char* name, std::size_t bytes) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << std::string(bytes, 'x');
    return p.string();
  };
  const std::string small = file_of("small.xyz", 1000), half = file_of("half.xyz", reuleaux::cli::kHugePagesMinBytes / 2),
                    whole = file_of("whole.xyz", reuleaux::cli::kHugePagesMinBytes), folder = dir.string();
  const auto worth = [](std::vector<std::string> args) {
    std::vector<char*> argv{const_cast<char*>("reuleaux")};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    return reuleaux::cli::worth_huge_pages(argv.data());
  };
  CHECK_FALSE(worth({"analyze", small}));
  CHECK_FALSE(worth({"analyze", "--json", half, "no-such-file.stl"}));
  CHECK(worth({"analyze", half, half}));  // the sizes add up
  CHECK(worth({"analyze", whole}));
  CHECK(worth({"batch", folder, "--jobs", "2"}));
  CHECK_FALSE(worth({"--version"}));
  fs::remove_all(dir);
}

TEST_CASE("the library's messages name option fields, and the program says them as its flags", "[cli]") {
  const std::string thread = std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/thread.obj";
  // The library itself names the field ...
  reuleaux::pipeline::PipelineOptions o;
  o.load.limits.max_elements = 10;
  const reuleaux::pipeline::Result lib = reuleaux::pipeline::run_pipeline(thread, o);
  CHECK_THAT(lib.error, Catch::Contains("(option max_elements)"));
  // ... and the program the flag that sets it, in its JSON and on the terminal alike.
  const Run json_run = run("analyze --json --max-elements 10 " + thread);
  CHECK(json_run.status == 1);
  CHECK_THAT(json_run.out, Catch::Contains("(--max-elements)"));
  CHECK_THAT(json_run.out, !Catch::Contains("option max_elements"));
  const Run batch = run("batch --max-elements 10 " + thread);
  CHECK_THAT(batch.out, Catch::Contains("(--max-elements)"));
}

namespace {

/// Processes whose command line mentions `needle` (the program's workers and readers are forks:
/// they carry the batch's command line).
int processes_mentioning(const std::string& needle) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid == std::to_string(getpid())) continue;
    std::ifstream in(e.path() / "cmdline", std::ios::binary);
    const std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmd.find(needle) != std::string::npos && cmd.find("/bin/reuleaux") != std::string::npos) ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("batch --timeout: a scene reader that hangs dies with its worker, and the output closes", "[cli][batch]") {
  // A file whose COLLADA reader loops; batch kills the worker after 2 s. Its reader must go too:
  // left running it held a core, grew without bound and kept `batch … | cat` open for minutes.
  // A copy under a name of its own: other tests may be reading the corpus's file at the same time.
  const std::filesystem::path dir = reuleaux::test::temp_dir("hang");
  const std::string name = "hang-" + std::to_string(getpid()) + ".dae";
  std::filesystem::copy_file(std::string(REULEAUX_SOURCE_DIR) + "/tests/data/crashers/assimp-hang.dae", dir / name,
                             std::filesystem::copy_options::overwrite_existing);
  const std::string hang = (dir / name).string();
  const auto t0 = std::chrono::steady_clock::now();
  // The batch's own error stream is silenced before the pipe; run() silences cat's.
  const std::string out = run("batch --timeout 2 --quiet " + hang + " 2>/dev/null | cat").out;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(seconds < 8);  // the pipe closed when the batch ended, not when an orphan did
  CHECK_THAT(out, Catch::Contains("timed out"));
  usleep(200000);
  CHECK(processes_mentioning(name) == 0);
}
