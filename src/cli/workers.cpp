#include "workers.hpp"
#include "args.hpp"

#include <reuleaux/spatial/threads.hpp>
#include <reuleaux/report/html.hpp>

#include <reuleaux/io/sandbox.hpp>
#include <reuleaux/report/format.hpp>
#include <reuleaux/report/report.hpp>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <cstdlib>
#include <cstring>
#include <poll.h>
#include <sstream>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace reuleaux::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// A worker process: it reads file indices, one a line, from `to` and answers each with one JSON
/// line on `from`. Kept for many files, so that its start-up (OpenMP's threads, PCL's statics, the
/// allocator's arenas) is paid once; replaced when it dies.
struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;
  bool busy = false;
  std::size_t index = 0;  ///< the file it works on, when busy
  std::string output;     ///< what it has sent of the current answer
  Clock::time_point started;
};

/// The test hook: the fault named for a file whose path contains the given text.
void inject_fault(const std::string& file) {
  const char* spec = std::getenv("REULEAUX_FAULT_INJECTION");
  if (!spec) return;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos || file.find(item.substr(colon + 1)) == std::string::npos) continue;
    const std::string fault = item.substr(0, colon);
    if (fault == "segv") std::raise(SIGSEGV);
    if (fault == "abort") std::abort();
    if (fault == "hang")
      for (;;) pause();
    if (fault == "alloc")
      for (;;) {
        char* p = new char[64 << 20];
        std::memset(p, 1, 64 << 20);  // touch it: untouched pages would not count against RSS
      }
  }
}

bool write_all(int fd, const std::string& s) {
  for (std::size_t off = 0; off < s.size();) {
    const ssize_t n = write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    off += std::size_t(n);
  }
  return true;
}

/// The worker's whole life: take an index, analyse that file, answer one JSON line; at the end of
/// its input exit without running the parent's destructors or flushing its buffers (they belong
/// to the parent).
[[noreturn]] void work(const std::vector<std::string>& files, int in, int out, const WorkerLimits& limits, const pipeline::PipelineOptions& options,
                       const WorkerOutputs& outputs) {
  if (limits.max_memory_mib > 0) {
    const auto bytes = rlim_t(limits.max_memory_mib * 1024 * 1024);
    const rlimit lim{bytes, bytes};
    setrlimit(RLIMIT_AS, &lim);
  }
  std::string pending;
  for (;;) {
    std::size_t nl;
    while ((nl = pending.find('\n')) == std::string::npos) {
      char buf[256];
      const ssize_t n = read(in, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) _exit(0);
      pending.append(buf, std::size_t(n));
    }
    const std::size_t index = std::stoul(pending.substr(0, nl));
    pending.erase(0, nl + 1);
    const std::string& file = files[index];
    std::string line;
    try {
      inject_fault(file);
      pipeline::Result r = pipeline::run_pipeline(file, options);
      r.error = with_flags(r.error);
      if (limits.max_memory_mib > 0 && r.error == file + ": out of memory")
        r.error = file + ": over the memory limit (--max-memory " + std::to_string(long(limits.max_memory_mib)) + " MiB)";
      line = report::json_line(report::to_json(r)) + "\n";  // one line: JSON escapes every newline inside strings
      if (!outputs.page_dir.empty() && r.part)
        if (const std::string err = report::write_part_page((std::filesystem::path(outputs.page_dir) / report::page_name(file)).string(), r, nullptr,
                                                            nullptr, report::kViewerScriptsName, outputs.index_name);
            !err.empty())
          std::fprintf(stderr, "reuleaux batch: %s\n", err.c_str());
      if (!outputs.labels_dir.empty() && r.ok())
        if (const std::string err = report::write_patch_labels(report::labels_path(outputs.labels_dir, file), r); !err.empty())
          std::fprintf(stderr, "reuleaux batch: %s\n", err.c_str());
    } catch (const std::bad_alloc&) {
      _exit(3);  // not even the result could be made: the parent reports the memory limit
    } catch (...) {
      _exit(4);
    }
    if (!write_all(out, line)) _exit(5);
  }
}

/// The result of a worker that ended: its own line when it wrote one and exited cleanly, else an
/// `ok: false` result that names how it ended.
json failure(const std::string& file, const std::string& why, const pipeline::PipelineOptions& options) {
  pipeline::Result r;
  r.file = file;
  r.options = options;
  r.error = file + ": " + why;
  return report::to_json(r);
}

/// Why a worker ended before it answered.
std::string death(int status, bool timed_out, const WorkerLimits& limits) {
  char buf[64];
  if (timed_out) {
    std::snprintf(buf, sizeof buf, "%g", limits.timeout_s);
    return std::string("timed out after ") + buf + " s (see --timeout)";
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    std::string why = "crashed: signal " + std::to_string(sig) + " (" + io::signal_name(sig) + ")";
    if (sig == SIGKILL) why += ", killed from outside (the kernel's out-of-memory killer?)";
    return why;
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3)
    return "over the memory limit (--max-memory " + std::to_string(long(limits.max_memory_mib)) + " MiB)";
  return "the worker ended without a result (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
}

}  // namespace

void run_isolated(const std::vector<std::string>& files, int jobs, const WorkerLimits& limits, const pipeline::PipelineOptions& options,
                  const std::function<void(std::size_t, const json&)>& done, const WorkerOutputs& outputs) {
  std::signal(SIGPIPE, SIG_IGN);  // a worker that died must not take the parent with it
  const std::size_t n_workers = std::min<std::size_t>(std::size_t(std::max(1, jobs)), files.size());
  std::vector<Worker> workers(n_workers);
  std::size_t next = 0, answered = 0;
  const auto timeout = std::chrono::duration<double>(limits.timeout_s);

  auto start = [&](Worker& w) {
    int to[2], from[2];
    if (pipe(to) != 0 || pipe(from) != 0) throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
    std::fflush(nullptr);  // nothing buffered in the parent may be written twice
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("cannot start a worker: ") + std::strerror(errno));
    if (pid == 0) {
      // A batch killed from outside (SIGKILL, a job's time limit) takes its workers along: a
      // worker stuck in a file must not outlive it, holding a core and the store.
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(0);  // the parent died before the line above
      close(to[1]), close(from[0]);
      for (const Worker& o : workers)
        if (o.pid > 0) close(o.to), close(o.from);
      // J workers share the cores: each gets cores / J threads (at least one), not one per core.
      spatial::set_threads(std::max(1, int(std::thread::hardware_concurrency()) / int(n_workers)));
      work(files, to[0], from[1], limits, options, outputs);
    }
    close(to[0]), close(from[1]);
    w = Worker{pid, to[1], from[0], false, 0, {}, {}};
  };
  auto stop = [&](Worker& w) {  // closes its pipes and reaps it; returns its wait status
    close(w.to), close(w.from);
    w.to = w.from = -1;  // poll skips negative descriptors; a reused number must not be polled
    int status = 0;
    while (waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    w.pid = -1;
    return status;
  };
  auto assign = [&](Worker& w) {
    if (next >= files.size()) return;
    w.busy = true, w.index = next++, w.output.clear(), w.started = Clock::now();
    write_all(w.to, std::to_string(w.index) + "\n");  // if it died, its end of file says so below
  };
  for (Worker& w : workers) start(w), assign(w);

  while (answered < files.size()) {
    std::vector<pollfd> p;
    for (const Worker& w : workers) p.push_back({w.from, POLLIN, 0});
    int wait_ms = 1000;
    if (limits.timeout_s > 0)
      for (const Worker& w : workers)
        if (w.busy) {
          const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(w.started + timeout - Clock::now()).count();
          wait_ms = int(std::clamp<long long>(left + 1, 0, wait_ms));
        }
    if (poll(p.data(), nfds_t(p.size()), wait_ms) < 0 && errno != EINTR)
      throw std::runtime_error(std::string("poll failed: ") + std::strerror(errno));
    for (std::size_t k = 0; k < workers.size(); ++k) {
      Worker& w = workers[k];
      if (w.pid < 0) continue;
      bool dead = false, timed_out = false;
      if (p[k].revents & (POLLIN | POLLHUP | POLLERR)) {
        char buf[65536];
        const ssize_t n = read(w.from, buf, sizeof buf);
        if (n > 0)
          w.output.append(buf, std::size_t(n));
        else if (n == 0 || errno != EINTR)
          dead = true;
      }
      if (w.busy && !w.output.empty() && w.output.back() == '\n') {
        json j;
        try {
          j = json::parse(w.output);
        } catch (const std::exception&) {
          j = failure(files[w.index], "the worker sent a malformed result", options);
        }
        done(w.index, j);
        ++answered;
        w.busy = false;
        assign(w);
      }
      if (!dead && w.busy && limits.timeout_s > 0 && Clock::now() - w.started > timeout) {
        kill(w.pid, SIGKILL);
        dead = timed_out = true;
      }
      if (!dead) continue;
      const int status = stop(w);
      if (w.busy) {
        done(w.index, failure(files[w.index], death(status, timed_out, limits), options));
        ++answered;
      }
      if (next < files.size()) start(w), assign(w);  // a dead worker is replaced
    }
  }
  for (Worker& w : workers)
    if (w.pid > 0) stop(w);  // end of input: each worker exits
}

}  // namespace reuleaux::cli
