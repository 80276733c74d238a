// The results store under load: 10⁴ rows (real result objects, one per generated file name)
// written by W processes at once, W = 2 and 8, into SQLite, PostgreSQL (when an address is given)
// and, as the baseline the store replaces, one JSON-lines file appended with O_APPEND as
// `batch --out` does. Reports rows per second of the whole run and the p50/p99 latency of one
// write, then reads everything back: nothing lost, nothing duplicated.
//   reuleaux_bench_store [--rows N] [--postgres postgresql://…] [--folder DIR]
#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/report/format.hpp>
#include <reuleaux/report/report.hpp>
#include <reuleaux/store/sha256.hpp>
#include <reuleaux/store/store.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using namespace reuleaux;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

struct Outcome {
  double seconds = 0, rows_per_s = 0, p50_ms = 0, p99_ms = 0, max_ms = 0;
  std::size_t rows_back = 0, distinct_back = 0;
  bool failed = false;
};

/// Row i of the run: the template object under the name of generated file i.
json object_for(const json& base, int i) {
  json j = base;
  j["file"] = "generated/part_" + std::to_string(i) + ".off";
  return j;
}

/// Forks `writers` processes; writer w writes rows i ≡ w (mod writers) with `write_one(i)` and
/// sends its latencies (ms) back through a pipe.
template <class Open, class Write>
Outcome run_writers(int rows, int writers, Open open_writer, Write write_one) {
  Outcome o;
  std::vector<std::pair<pid_t, int>> children;
  const auto t0 = Clock::now();
  for (int w = 0; w < writers; ++w) {
    int fd[2];
    if (pipe(fd) != 0) std::perror("pipe"), std::exit(1);
    const pid_t pid = fork();
    if (pid == 0) {
      close(fd[0]);
      int status = 0;
      std::vector<double> latency;
      try {
        auto sink = open_writer();
        for (int i = w; i < rows; i += writers) {
          const auto s = Clock::now();
          write_one(sink, i);
          latency.push_back(std::chrono::duration<double, std::milli>(Clock::now() - s).count());
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "writer %d: %s\n", w, e.what());
        status = 1;
      }
      const auto bytes = latency.size() * sizeof(double);
      for (std::size_t off = 0; off < bytes;) {
        const ssize_t n = write(fd[1], reinterpret_cast<const char*>(latency.data()) + off, bytes - off);
        if (n <= 0) break;
        off += std::size_t(n);
      }
      _exit(status);
    }
    close(fd[1]);
    children.emplace_back(pid, fd[0]);
  }
  std::vector<double> all;
  for (auto [pid, fd] : children) {
    std::vector<double> buf(std::size_t(rows) + 1);
    std::size_t got = 0;
    for (ssize_t n; (n = read(fd, reinterpret_cast<char*>(buf.data()) + got, buf.size() * sizeof(double) - got)) > 0;) got += std::size_t(n);
    close(fd);
    all.insert(all.end(), buf.begin(), buf.begin() + long(got / sizeof(double)));
    int status = 0;
    waitpid(pid, &status, 0);
    o.failed |= !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  o.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  o.rows_per_s = rows / o.seconds;
  std::sort(all.begin(), all.end());
  if (!all.empty()) {
    o.p50_ms = all[all.size() / 2], o.p99_ms = all[std::min(all.size() - 1, all.size() * 99 / 100)], o.max_ms = all.back();
  }
  return o;
}

Outcome bench_store(const std::string& target, int rows, int writers, const json& base) {
  Outcome o = run_writers(
      rows, writers, [&] { return store::open(target, store::Access::write); },
      [&](std::unique_ptr<store::Store>& db, int i) { db->put(store::row_of(object_for(base, i), store::sha256_hex(std::to_string(i)))); });
  std::set<std::string> files;
  store::open(target, store::Access::read)->each("", true, [&](store::Row&& r) {
    ++o.rows_back;
    if (json::parse(r.json)["file"] == r.file) files.insert(r.file);
  });
  o.distinct_back = files.size();
  return o;
}

Outcome bench_jsonl(const std::string& path, int rows, int writers, const json& base) {
  // One write(2) per line on an O_APPEND descriptor: the kernel appends each whole (for a
  // regular file the offset update and the write are one step), as batch --out relies on.
  Outcome o = run_writers(
      rows, writers, [&] { return open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644); },
      [&](int fd, int i) {
        const std::string line = report::json_line(object_for(base, i)) + "\n";
        if (write(fd, line.data(), line.size()) != ssize_t(line.size())) throw std::runtime_error("short write");
      });
  std::ifstream in(path);
  std::set<std::string> files;
  for (std::string line; std::getline(in, line);) {
    ++o.rows_back;
    try {
      files.insert(json::parse(line)["file"].get<std::string>());
    } catch (const std::exception&) {
    }
  }
  o.distinct_back = files.size();
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  int rows = 10000;
  std::string postgres, folder = (fs::temp_directory_path() / ("reuleaux_bench_store_" + std::to_string(getpid()))).string();
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--rows"))
      rows = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--postgres"))
      postgres = argv[i + 1];
    else if (!std::strcmp(argv[i], "--folder"))
      folder = argv[i + 1];
  }
  fs::create_directories(folder);
  const pipeline::PipelineOptions options;
  const json base = report::to_json(pipeline::run_pipeline(std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/thread.obj", options));
  std::printf("%d rows of %zu bytes of JSON each (thread.obj's result under 10^4 generated names), W processes writing at once.\n\n", rows,
              report::json_line(base).size());
  std::printf("| store | writers | rows/s | p50 write (ms) | p99 write (ms) | max (ms) | rows read back | distinct | ratio to JSONL rows/s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int writers : {2, 8}) {
    const std::string jsonl = folder + "/w" + std::to_string(writers) + ".jsonl";
    fs::remove(jsonl);
    const Outcome peer = bench_jsonl(jsonl, rows, writers, base);
    auto line = [&](const char* name, const Outcome& o) {
      std::printf("| %s | %d | %.0f | %.3f | %.3f | %.1f | %zu | %zu | %.2f |%s\n", name, writers, o.rows_per_s, o.p50_ms, o.p99_ms, o.max_ms,
                  o.rows_back, o.distinct_back, o.rows_per_s / peer.rows_per_s,
                  o.failed || o.distinct_back != std::size_t(rows) ? " **lost or failed**" : "");
    };
    line("JSON lines, O_APPEND (baseline)", peer);
    const std::string sqlite = folder + "/w" + std::to_string(writers) + ".sqlite";
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(sqlite + suffix);
    line("SQLite, WAL", bench_store(sqlite, rows, writers, base));
    if (!postgres.empty()) {
      store::open(postgres, store::Access::write);  // a fresh table per run: created if missing, then emptied
      std::FILE* p = popen(("psql '" + postgres + "' -q -c 'truncate results' 2>&1").c_str(), "r");
      if (p) pclose(p);
      line("PostgreSQL 15", bench_store(postgres, rows, writers, base));
    }
  }
  fs::remove_all(folder);
  return 0;
}
