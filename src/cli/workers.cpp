#include "workers.hpp"

#include "format.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <poll.h>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace reuleaux::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Worker {
  std::size_t index = 0;
  pid_t pid = -1;
  int fd = -1;  ///< read end of the pipe the worker writes its result line to
  std::string output;
  Clock::time_point started;
  bool timed_out = false;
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

/// The worker's whole life: analyse, write one JSON line, exit without running the parent's
/// destructors or flushing its buffers (they belong to the parent).
[[noreturn]] void work(const std::string& file, int fd, const WorkerLimits& limits, const io::PartOptions& popt, const AnalysisOptions& aopt) {
  if (limits.max_memory_mib > 0) {
    const auto bytes = rlim_t(limits.max_memory_mib * 1024 * 1024);
    const rlimit lim{bytes, bytes};
    setrlimit(RLIMIT_AS, &lim);
  }
  std::string line;
  try {
    inject_fault(file);
    Result r = run_file(file, popt, aopt);
    if (limits.max_memory_mib > 0 && r.error == file + ": out of memory")
      r.error = file + ": over the memory limit (--max-memory " + std::to_string(long(limits.max_memory_mib)) + " MiB)";
    line = json_line(to_json(r)) + "\n";
  } catch (const std::bad_alloc&) {
    _exit(3);  // not even the result could be made: the parent reports the memory limit
  } catch (...) {
    _exit(4);
  }
  for (std::size_t off = 0; off < line.size();) {
    const ssize_t n = write(fd, line.data() + off, line.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(5);
    off += std::size_t(n);
  }
  _exit(0);
}

std::string signal_name(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGABRT: return "SIGABRT";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    default: return sigabbrev_np(sig) ? std::string("SIG") + sigabbrev_np(sig) : "unknown";
  }
}

/// The result of a worker that ended: its own line when it wrote one and exited cleanly, else an
/// `ok: false` result that names how it ended.
json outcome(const std::string& file, const Worker& w, int status, const WorkerLimits& limits) {
  if (!w.timed_out && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    try {
      return json::parse(w.output);
    } catch (const std::exception&) {
      // fall through: a torn line is reported as a failure of the worker
    }
  }
  std::string why;
  char buf[64];
  if (w.timed_out) {
    std::snprintf(buf, sizeof buf, "%g", limits.timeout_s);
    why = std::string("timed out after ") + buf + " s (see --timeout)";
  } else if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    why = "crashed: signal " + std::to_string(sig) + " (" + signal_name(sig) + ")";
    if (sig == SIGKILL) why += ", killed from outside (the kernel's out-of-memory killer?)";
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 3) {
    why = "over the memory limit (--max-memory " + std::to_string(long(limits.max_memory_mib)) + " MiB)";
  } else {
    why = "the worker ended without a result (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
  }
  Result r;
  r.file = file;
  r.error = file + ": " + why;
  return to_json(r);
}

}  // namespace

void run_isolated(const std::vector<std::string>& files, int jobs, const WorkerLimits& limits, const io::PartOptions& popt,
                  const AnalysisOptions& aopt, const std::function<void(std::size_t, const json&)>& done) {
  std::signal(SIGPIPE, SIG_IGN);
  std::vector<Worker> running;
  std::size_t next = 0;
  const auto timeout = std::chrono::duration<double>(limits.timeout_s);
  auto finish = [&](std::size_t k, int status) {
    done(running[k].index, outcome(files[running[k].index], running[k], status, limits));
    running.erase(running.begin() + std::ptrdiff_t(k));
  };
  while (next < files.size() || !running.empty()) {
    while (next < files.size() && int(running.size()) < std::max(1, jobs)) {
      int fds[2];
      if (pipe(fds) != 0) throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
      std::fflush(nullptr);  // nothing buffered in the parent may be written twice
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error(std::string("cannot start a worker: ") + std::strerror(errno));
      if (pid == 0) {
        close(fds[0]);
        for (const Worker& w : running) close(w.fd);
        work(files[next], fds[1], limits, popt, aopt);
      }
      close(fds[1]);
      running.push_back({next++, pid, fds[0], {}, Clock::now(), false});
    }
    // Wait for output, an end of file, or the nearest deadline.
    std::vector<pollfd> p;
    for (const Worker& w : running) p.push_back({w.fd, POLLIN, 0});
    int wait_ms = 1000;
    if (limits.timeout_s > 0)
      for (const Worker& w : running) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(w.started + timeout - Clock::now()).count();
        wait_ms = int(std::clamp<long long>(left + 1, 0, wait_ms));
      }
    if (poll(p.data(), nfds_t(p.size()), wait_ms) < 0 && errno != EINTR)
      throw std::runtime_error(std::string("poll failed: ") + std::strerror(errno));
    for (std::size_t k = running.size(); k-- > 0;) {
      Worker& w = running[k];
      bool ended = false;
      if (p[k].revents & (POLLIN | POLLHUP | POLLERR)) {
        char buf[65536];
        const ssize_t n = read(w.fd, buf, sizeof buf);
        if (n > 0) w.output.append(buf, std::size_t(n));
        else if (n == 0 || errno != EINTR) ended = true;
      }
      if (!ended && limits.timeout_s > 0 && Clock::now() - w.started > timeout) {
        w.timed_out = true;
        kill(w.pid, SIGKILL);
        ended = true;
      }
      if (!ended) continue;
      close(w.fd);
      int status = 0;
      while (waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
      }
      finish(k, status);
    }
  }
}

}  // namespace reuleaux::cli
