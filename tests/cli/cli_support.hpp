// What the end-to-end tests of the program share: running it, its JSON lines, a folder of parts.
#pragma once

#include <catch2/catch.hpp>

#include <reuleaux/io/write.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "support.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace reuleaux::test::cli {

namespace fs = std::filesystem;
using nlohmann::json;

inline const std::string kProgram = std::string(REULEAUX_BINARY_DIR) + "/bin/reuleaux";

struct Run {
  int status;
  std::string out;
};

/// The program's exit status and standard output (with its standard error too when asked).
inline Run run(const std::string& args, bool with_stderr = false) {
  const std::string cmd = kProgram + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int rc = pclose(p);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

inline std::vector<json> json_lines(const std::string& text) {
  std::vector<json> out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    out.push_back(json::parse(text.substr(start, end - start)));  // throws on a torn line
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

inline fs::path sample_folder(const std::string& name) {
  const fs::path d = reuleaux::test::temp_dir("cli_" + name);
  fs::create_directories(d / "sub");
  using namespace reuleaux;
  io::write_stl_binary((d / "torus.stl").string(), shapes::make("torus", {32, 4}).mesh);
  io::write_obj((d / "box.obj").string(), shapes::make("box", {8, 2}).mesh);
  io::write_off((d / "sub" / "tube.off").string(), shapes::make("tube", {32, 4}).mesh);
  std::ofstream(d / "sub" / "broken.stl") << "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0";
  std::ofstream(d / "notes.md") << "not a part";
  return d;
}

/// Standard output and error together.
inline Run run_all(const std::string& args) { return run(args, true); }

}  // namespace reuleaux::test::cli
