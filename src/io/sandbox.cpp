#include <reuleaux/io/sandbox.hpp>

#include "bytes.hpp"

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

/// Writes all of `data` to fd; false when the pipe closed.
bool write_all(int fd, const char* c, std::size_t n) {
  while (n > 0) {
    const ssize_t w = write(fd, c, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    c += w, n -= std::size_t(w);
  }
  return true;
}

/// The child's side: a status byte ('R' result, 'E' error), then the result's bytes or the
/// error's text.
[[noreturn]] void child(const std::string& path, const std::function<std::string()>& work, int fd) {
  std::string msg;
  try {
    msg = "R" + work();
  } catch (const LoadError& e) {
    // The reason without the "path: " prefix, which the parent adds again.
    const std::string what = e.what();
    msg = "E" + (what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what);
  } catch (const std::exception& e) {
    msg = std::string("E") + e.what();
  }
  _exit(write_all(fd, msg.data(), msg.size()) ? 0 : 1);
}

std::string assimp_reader_name(const std::string& path) {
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

std::string run_isolated(const std::string& path, const std::string& reader, double timeout_s, const std::function<std::string()>& work) {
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
    // behind must not keep a `batch … | tail` waiting, and a library's assertion messages would
    // read as ours; the parent names the failure instead), no other descriptor of the parent's.
    const int null = open("/dev/null", O_RDWR);
    if (null >= 0) dup2(null, STDIN_FILENO), dup2(null, STDOUT_FILENO), dup2(null, STDERR_FILENO);
    if (fds[1] > 3) close_range(3, unsigned(fds[1]) - 1, 0);
    close_range(unsigned(fds[1]) + 1, ~0U, 0);
    child(path, work, fds[1]);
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
    throw LoadError(path, reader + " did not finish within " + t + " s (a damaged file?)");
  }
  if (WIFSIGNALED(status))
    throw LoadError(path, reader + " crashed on this file: signal " + std::to_string(WTERMSIG(status)) + " (" + signal_name(WTERMSIG(status)) +
                              "); the file is damaged or uses a feature the reader mishandles");
  if (msg.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 0) throw LoadError(path, reader + " ended without a result");
  if (msg[0] == 'E') throw LoadError(path, msg.substr(1));
  if (msg[0] != 'R') throw LoadError(path, reader + " sent a malformed result");
  return msg.substr(1);
}

MeshFile read_mesh_isolated(const std::string& path, const LoadLimits& limits, double timeout_s) {
  const std::string reader = assimp_reader_name(path);
  const std::string msg = run_isolated(path, reader, timeout_s, [&] {
    const MeshFile f = read_mesh(path, limits);
    bytes::Out o;
    o.matrix(f.mesh.vertices), o.matrix(f.mesh.faces);
    o.value(std::uint64_t(f.meshes)), o.value(std::uint64_t(f.non_triangles));
    o.value(f.unit_in_metres ? *f.unit_in_metres : std::nan(""));
    // The parts: the node names, then the node of every face.
    o.value(std::uint64_t(f.node_names.size()));
    for (const std::string& n : f.node_names) o.text(n);
    o.ints(f.face_node);
    return o.data;
  });
  MeshFile f;
  f.format = path.substr(path.rfind('.') + 1);
  try {
    bytes::In in{msg, limits.max_elements};
    f.mesh.vertices = in.matrix<Eigen::Matrix3Xd>();
    f.mesh.faces = in.matrix<Eigen::Matrix3Xi>();
    f.meshes = std::size_t(in.value<std::uint64_t>());
    f.non_triangles = std::size_t(in.value<std::uint64_t>());
    if (const double unit = in.value<double>(); !std::isnan(unit)) f.unit_in_metres = unit;
    const auto nodes = in.value<std::uint64_t>();
    if (nodes > std::uint64_t(f.mesh.faces.cols())) throw bytes::Malformed();
    for (std::uint64_t k = 0; k < nodes; ++k) f.node_names.push_back(in.text());
    f.face_node = in.ints();
    if (!in.done() || f.face_node.size() != std::size_t(f.mesh.faces.cols())) throw bytes::Malformed();
  } catch (const bytes::Malformed&) {
    throw LoadError(path, reader + " sent a malformed result");
  }
  // The child read the indices from assimp; check them here, where a bad one would be used.
  const Eigen::Index nv = f.mesh.vertices.cols();
  if (f.mesh.faces.size() > 0 && (f.mesh.faces.minCoeff() < 0 || f.mesh.faces.maxCoeff() >= nv))
    throw LoadError(path, reader + " returned a face index out of range");
  for (int n : f.face_node)
    if (n < 0 || std::size_t(n) >= f.node_names.size()) throw LoadError(path, reader + " returned a node index out of range");
  return f;
}

}  // namespace reuleaux::io
