#include "batch.hpp"

#include "format.hpp"
#include "workers.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <thread>
#include <unistd.h>

namespace reuleaux::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> collect(const std::vector<std::string>& paths, std::vector<std::string>& missing) {
  std::vector<std::string> files;
  for (const auto& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> found;
      for (auto it = fs::recursive_directory_iterator(p, fs::directory_options::skip_permission_denied, ec);
           it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (ec) break;
        // .txt is read when named, but not collected from folders, where it is mostly prose.
        const std::string name = it->path().string();
        if (it->is_regular_file(ec) && io::is_supported(name) && it->path().extension() != ".txt") found.push_back(name);
      }
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(p, ec)) {
      files.push_back(p);
    } else {
      missing.push_back(p);
      files.push_back(p);  // reported as a failure of its own
    }
  }
  return files;
}

/// Identity of a file for --resume: path, size and modification time.
std::string file_key(const std::string& path, std::uintmax_t size, std::int64_t mtime) {
  return path + "\n" + std::to_string(size) + "\n" + std::to_string(mtime);
}
std::string file_key(const std::string& path) {
  const FileIdentity id = file_identity(path);
  return id.ok ? file_key(path, id.size, id.mtime) : path;
}

/// The file a result line names: `file_bytes` holds the exact bytes when the name is not UTF-8.
std::string file_of(const json& j) {
  return j.contains("file_bytes") ? percent_decoded(j["file_bytes"].get<std::string>()) : j["file"].get<std::string>();
}

/// Reads the JSON lines of an earlier run, dropping a torn last line (an interrupted write) so
/// that appending keeps the file valid. Returns the keys of the files done.
std::set<std::string> read_done(const std::string& out, bool retry_failed, std::map<std::string, json>& previous) {
  std::set<std::string> done;
  std::ifstream in(out, std::ios::binary);
  if (!in) return done;
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const auto last_nl = content.rfind('\n');
  const std::size_t valid = last_nl == std::string::npos ? 0 : last_nl + 1;
  if (valid != content.size()) fs::resize_file(out, valid);
  std::size_t start = 0;
  while (start < valid) {
    const std::size_t end = content.find('\n', start);
    const std::string line = content.substr(start, end - start);
    start = end + 1;
    try {
      const json j = json::parse(line);
      if (!j.contains("file") || !j.contains("file_size") || !j.contains("file_mtime")) continue;
      const std::string file = file_of(j);
      previous[file] = j;  // a later line for the same file supersedes an earlier one
      if (retry_failed && !j.value("ok", false)) continue;
      done.insert(file_key(file, j["file_size"].get<std::uintmax_t>(), j["file_mtime"].get<std::int64_t>()));
    } catch (const std::exception&) {
      // A line that is not JSON is left as it is and not counted.
    }
  }
  return done;
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

double angle_deg(const json& a, const json& b) {
  const Eigen::Vector3d x(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
  const Eigen::Vector3d y(b[0].get<double>(), b[1].get<double>(), b[2].get<double>());
  return std::atan2(x.cross(y).norm(), std::abs(x.dot(y))) * 180 / M_PI;
}
Eigen::Vector3d v3(const json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }

}  // namespace

std::string compare_with_label(const json& r, const json& label) {
  if (!r.value("ok", false)) return "failed: " + r.value("error", std::string("?"));
  const json& s = r["symmetry"];
  const std::string want = label.value("class", std::string()), got = s.value("class", std::string());
  if (want != got) return "class " + got + ", expected " + want;
  const double size = label.value("size", 2 * r["frame"].value("scale", 1.0));
  std::string diff;
  auto note = [&](const std::string& what, double value, double limit) {
    if (!(value <= limit)) diff += (diff.empty() ? "" : "; ") + what + " " + std::to_string(value);
  };
  // Labels name the axis as in the output ("axis": {"point", "direction"}) or as
  // "axis_point"/"axis_dir" (../shared/data/labels.json).
  const json axis_dir = label.contains("axis") ? label["axis"]["direction"] : label.value("axis_dir", json());
  const json axis_point = label.contains("axis") ? label["axis"]["point"] : label.value("axis_point", json());
  if (!axis_dir.is_null() && s.contains("axis")) {
    note("axis angle (deg)", angle_deg(axis_dir, s["axis"]["direction"]), 2.0);
    if (!axis_point.is_null()) {
      const Eigen::Vector3d d = v3(axis_dir).normalized();
      const Eigen::Vector3d r0 = v3(s["axis"]["point"]) - v3(axis_point);
      note("axis offset (of size)", (r0 - r0.dot(d) * d).norm() / size, 0.02);
    }
  }
  if (label.contains("pitch") && s.contains("pitch"))
    note("pitch error (relative)", std::abs(s["pitch"].get<double>() - label["pitch"].get<double>()) / std::abs(label["pitch"].get<double>()), 0.05);
  if (label.contains("direction") && s.contains("direction")) note("direction angle (deg)", angle_deg(label["direction"], s["direction"]), 2.0);
  if (label.contains("center") && s.contains("center")) note("centre offset (of size)", (v3(label["center"]) - v3(s["center"])).norm() / size, 0.02);
  if (label.contains("normal") && s.contains("normal")) note("normal angle (deg)", angle_deg(label["normal"], s["normal"]), 2.0);
  if (label.contains("radius") && s.contains("radius"))
    note("radius error (relative)", std::abs(s["radius"].get<double>() - label["radius"].get<double>()) / label["radius"].get<double>(), 0.05);
  return diff;
}

int run_batch(const BatchOptions& b, const io::PartOptions& popt, const AnalysisOptions& aopt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> missing;
  std::vector<std::string> files = collect(b.paths, missing);

  std::map<std::string, json> previous;
  std::set<std::string> done;
  if (b.resume && !b.out.empty()) done = read_done(b.out, b.retry_failed, previous);
  std::vector<std::string> todo;
  std::size_t skipped = 0;
  for (const auto& f : files) {
    if (done.count(file_key(f))) ++skipped;
    else todo.push_back(f);
  }

  std::ofstream out;
  if (!b.out.empty()) {
    out.open(b.out, b.resume ? std::ios::app : std::ios::trunc);
    if (!out) {
      std::cerr << "reuleaux batch: cannot write " << b.out << "\n";
      return 2;
    }
  }
  const bool tty = isatty(STDERR_FILENO);
  const int jobs = b.jobs > 0 ? b.jobs : int(std::max(1u, std::thread::hardware_concurrency()));
  std::size_t finished = 0;
  std::map<std::string, json> results = previous;
  // Results are taken as the workers finish them; a line is written whole, and flushed, so that an
  // interruption leaves whole lines only.
  run_isolated(todo, jobs, b.limits, popt, aopt, [&](std::size_t i, const json& j) {
    const std::string line = json_line(j) + "\n";
    if (out.is_open()) {
      out << line;
      out.flush();
    } else {
      std::cout << line << std::flush;
    }
    results[todo[i]] = j;
    ++finished;
    if (b.quiet) return;
    const bool ok = j.value("ok", false);
    if (tty) {
      const int width = 30, filled = int(width * finished / std::max<std::size_t>(1, todo.size()));
      std::fprintf(stderr, "\r[%s%s] %zu/%zu %-40.40s", std::string(std::size_t(filled), '#').c_str(),
                   std::string(std::size_t(width - filled), '.').c_str(), finished, todo.size(), fs::path(todo[i]).filename().c_str());
      std::fflush(stderr);
    } else {
      // An error names its file already.
      if (ok) std::fprintf(stderr, "%zu/%zu %s: %s\n", finished, todo.size(), todo[i].c_str(), j["symmetry"]["class"].get<std::string>().c_str());
      else std::fprintf(stderr, "%zu/%zu %s\n", finished, todo.size(), j.value("error", std::string("?")).c_str());
    }
  });
  if (tty && !b.quiet) std::fprintf(stderr, "\n");

  // Summary over everything in the output, this run and the resumed one.
  std::map<std::string, int> per_class;
  int failures = 0;
  std::vector<std::pair<std::string, std::string>> failed;
  for (const auto& [file, j] : results) {
    if (!j.value("ok", false)) {
      ++failures;
      failed.emplace_back(file, j.value("error", std::string()));
    } else {
      per_class[j["symmetry"]["class"].get<std::string>()]++;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "\n%-14s %5s\n", "class", "files");
  for (const auto& [c, n] : per_class) std::fprintf(stderr, "%-14s %5d\n", c.c_str(), n);
  std::fprintf(stderr, "%-14s %5d\n", "failed", failures);
  std::fprintf(stderr, "%zu files (%zu analysed now, %zu resumed) in %.1f s with %d jobs\n", results.size(), todo.size(), skipped, secs, jobs);
  for (const auto& [f, e] : failed) std::fprintf(stderr, "  failed: %s\n", e.c_str());

  if (!b.csv.empty()) {
    std::ofstream csv(b.csv);
    csv << "file,ok,class,dof,axis_px,axis_py,axis_pz,axis_dx,axis_dy,axis_dz,pitch,radius,margin,grippable,error\n";
    for (const auto& [file, j] : results) {
      csv << csv_escape(file) << ',' << (j.value("ok", false) ? "true" : "false") << ',';
      if (j.value("ok", false)) {
        const json& s = j["symmetry"];
        csv << s["class"].get<std::string>() << ',' << s["dof"].get<int>();
        for (int k = 0; k < 3; ++k) csv << ',' << (s.contains("axis") ? std::to_string(s["axis"]["point"][k].get<double>()) : "");
        for (int k = 0; k < 3; ++k) csv << ',' << (s.contains("axis") ? std::to_string(s["axis"]["direction"][k].get<double>()) : "");
        csv << ',' << (s.contains("pitch") ? std::to_string(s["pitch"].get<double>()) : "") << ','
            << (s.contains("radius") ? std::to_string(s["radius"].get<double>()) : "") << ',' << s["margin"].get<double>() << ','
            << (j["grippable"].is_boolean() ? (j["grippable"].get<bool>() ? "true" : "false") : "") << ",\n";
      } else {
        csv << ",,,,,,,,,,,,," << csv_escape(j.value("error", std::string())) << '\n';
      }
    }
  }

  if (!b.labels.empty()) {
    std::ifstream in(b.labels);
    json labels;
    try {
      in >> labels;
    } catch (const std::exception& e) {
      std::cerr << "reuleaux batch: " << b.labels << ": not valid JSON (" << e.what() << ")\n";
      return 2;
    }
    const fs::path base = fs::path(b.labels).parent_path();
    int agree = 0, compared = 0;
    std::fprintf(stderr, "\ncomparison with %s:\n", b.labels.c_str());
    for (const auto& [file, j] : results) {
      const std::string rel = fs::relative(file, base).generic_string();
      if (!labels.contains(rel)) continue;
      ++compared;
      const std::string diff = compare_with_label(j, labels[rel]);
      if (diff.empty()) ++agree;
      else std::fprintf(stderr, "  disagrees: %s: %s\n", rel.c_str(), diff.c_str());
    }
    std::fprintf(stderr, "%d of %d labelled files agree with the ground truth\n", agree, compared);
  }
  // Disagreements with the labels are reported above; the exit status speaks of failures only.
  return failures > 0 ? 1 : 0;
}

}  // namespace reuleaux::cli
