#include <reuleaux/io/sandbox.hpp>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <string_view>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace reuleaux::io {
namespace {

/// The message across the pipe: a status byte ('M' mesh, 'E' error), then for a mesh the counts,
/// the unit (NaN for none) and the raw arrays; for an error its text.
struct Writer {
  int fd;
  bool ok = true;
  void bytes(const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    while (ok && n > 0) {
      const ssize_t w = write(fd, c, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0)
        ok = false;
      else
        c += w, n -= std::size_t(w);
    }
  }
  template <class T>
  void value(T x) {
    bytes(&x, sizeof x);
  }
};

[[noreturn]] void child(const std::string& path, const LoadLimits& limits, int fd) {
  Writer w{fd};
  try {
    const MeshFile f = read_mesh(path, limits);
    w.value('M');
    w.value(std::uint64_t(f.mesh.vertices.cols()));
    w.value(std::uint64_t(f.mesh.faces.cols()));
    w.value(std::uint64_t(f.meshes));
    w.value(std::uint64_t(f.non_triangles));
    w.value(f.unit_in_metres ? *f.unit_in_metres : std::nan(""));
    w.bytes(f.mesh.vertices.data(), sizeof(double) * std::size_t(f.mesh.vertices.size()));
    w.bytes(f.mesh.faces.data(), sizeof(int) * std::size_t(f.mesh.faces.size()));
    // The parts: node count, each name as length and bytes, then the node of every face.
    w.value(std::uint64_t(f.node_names.size()));
    for (const std::string& n : f.node_names) w.value(std::uint64_t(n.size())), w.bytes(n.data(), n.size());
    w.bytes(f.face_node.data(), sizeof(int) * f.face_node.size());
  } catch (const LoadError& e) {
    // The reason without the "path: " prefix, which the parent adds again.
    const std::string what = e.what();
    const std::string reason = what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what;
    w.value('E');
    w.bytes(reason.data(), reason.size());
  } catch (const std::exception& e) {
    w.value('E');
    w.bytes(e.what(), std::strlen(e.what()));
  }
  _exit(w.ok ? 0 : 1);
}

std::string reader_name(const std::string& path) {
  const auto dot = path.rfind('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : ext) c = char(std::toupper(static_cast<unsigned char>(c)));
  if (ext == "DAE") ext = "COLLADA";
  return "the " + (ext.empty() ? std::string("scene") : ext) + " reader (assimp)";
}

}  // namespace

std::string signal_name(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return abbrev ? std::string("SIG") + abbrev : "unknown";
}

MeshFile read_mesh_isolated(const std::string& path, const LoadLimits& limits, double timeout_s) {
  int fds[2];
  if (pipe(fds) != 0) throw LoadError(path, std::string("cannot create a pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]), close(fds[1]);
    throw LoadError(path, std::string("cannot start the reader process: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // The reader dies with the process that started it, whatever ends that one (a batch's
    // --timeout kills its worker with SIGKILL, which no handler sees): a reader looping on a
    // damaged file must not go on holding a core, its memory and the batch's standard output.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(1);  // the parent died before the line above
    close(fds[0]);
    // It keeps only its pipe: no standard output or error of the program's (a reader left
    // behind must not keep a `batch … | tail` waiting, and assimp's assertion messages would
    // read as ours; the parent names the failure instead), no other descriptor of the parent's.
    const int null = open("/dev/null", O_RDWR);
    if (null >= 0) dup2(null, STDIN_FILENO), dup2(null, STDOUT_FILENO), dup2(null, STDERR_FILENO);
    if (fds[1] > 3) close_range(3, unsigned(fds[1]) - 1, 0);
    close_range(unsigned(fds[1]) + 1, ~0U, 0);
    child(path, limits, fds[1]);
  }
  close(fds[1]);
  std::string msg;
  bool timed_out = false;
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    int wait_ms = -1;
    if (timeout_s > 0) {
      const double left = timeout_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (left <= 0) {
        timed_out = true;
        kill(pid, SIGKILL);
        break;
      }
      wait_ms = int(left * 1000) + 1;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int r = poll(&p, 1, wait_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) continue;  // the deadline is checked above
    char buf[1 << 16];
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    msg.append(buf, std::size_t(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    char t[32];
    std::snprintf(t, sizeof t, "%.0f", timeout_s);
    throw LoadError(path, reader_name(path) + " did not finish within " + t + " s (a damaged file?)");
  }
  if (WIFSIGNALED(status))
    throw LoadError(path, reader_name(path) + " crashed on this file: signal " + std::to_string(WTERMSIG(status)) + " (" +
                              signal_name(WTERMSIG(status)) + "); the file is damaged or uses a feature the reader mishandles");
  if (msg.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 0) throw LoadError(path, reader_name(path) + " ended without a result");
  if (msg[0] == 'E') throw LoadError(path, msg.substr(1));
  // 'M': the header, then exactly the arrays it announces.
  constexpr std::size_t head = 1 + 4 * sizeof(std::uint64_t) + sizeof(double);
  std::uint64_t nv = 0, nf = 0, meshes = 0, non_tri = 0;
  double unit = 0;
  if (msg[0] != 'M' || msg.size() < head) throw LoadError(path, reader_name(path) + " sent a malformed result");
  const char* p = msg.data() + 1;
  std::memcpy(&nv, p, 8), std::memcpy(&nf, p + 8, 8), std::memcpy(&meshes, p + 16, 8), std::memcpy(&non_tri, p + 24, 8);
  std::memcpy(&unit, p + 32, 8);
  if (nv > limits.max_elements || nf > limits.max_elements || msg.size() < head + 24 * nv + 12 * nf + 8)
    throw LoadError(path, reader_name(path) + " sent a malformed result");
  MeshFile f;
  f.format = path.substr(path.rfind('.') + 1);
  f.meshes = std::size_t(meshes);
  f.non_triangles = std::size_t(non_tri);
  if (!std::isnan(unit)) f.unit_in_metres = unit;
  f.mesh.vertices.resize(3, Eigen::Index(nv));
  f.mesh.faces.resize(3, Eigen::Index(nf));
  std::memcpy(f.mesh.vertices.data(), msg.data() + head, 24 * nv);
  std::memcpy(f.mesh.faces.data(), msg.data() + head + 24 * nv, 12 * nf);
  // The child read the indices from assimp; check them here, where a bad one would be used.
  if (nf > 0 && (f.mesh.faces.minCoeff() < 0 || f.mesh.faces.maxCoeff() >= Eigen::Index(nv)))
    throw LoadError(path, reader_name(path) + " returned a face index out of range");
  // The parts, every length checked against what is left before it is used.
  std::size_t at = head + 24 * nv + 12 * nf;
  auto take = [&](std::size_t n) {
    if (msg.size() - at < n) throw LoadError(path, reader_name(path) + " sent a malformed result");
    const char* q = msg.data() + at;
    at += n;
    return q;
  };
  std::uint64_t nodes = 0;
  std::memcpy(&nodes, take(8), 8);
  if (nodes > nf) throw LoadError(path, reader_name(path) + " sent a malformed result");
  for (std::uint64_t k = 0; k < nodes; ++k) {
    std::uint64_t len = 0;
    std::memcpy(&len, take(8), 8);
    if (len > msg.size()) throw LoadError(path, reader_name(path) + " sent a malformed result");
    const char* q = take(std::size_t(len));
    f.node_names.emplace_back(q, std::size_t(len));
  }
  f.face_node.resize(std::size_t(nf));
  if (nf > 0) std::memcpy(f.face_node.data(), take(4 * std::size_t(nf)), 4 * std::size_t(nf));
  if (at != msg.size()) throw LoadError(path, reader_name(path) + " sent a malformed result");
  for (int n : f.face_node)
    if (n < 0 || std::uint64_t(n) >= nodes) throw LoadError(path, reader_name(path) + " returned a node index out of range");
  return f;
}

}  // namespace reuleaux::io
