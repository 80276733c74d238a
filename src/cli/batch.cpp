#include "batch.hpp"

#include <reuleaux/io/file_types.hpp>

#include <reuleaux/report/html.hpp>

#include "workers.hpp"

#include <reuleaux/spatial/threads.hpp>
#include <reuleaux/store/sha256.hpp>
#include <reuleaux/store/plan.hpp>
#include <reuleaux/store/store.hpp>

#include <reuleaux/shapes/shapes.hpp>

#include <reuleaux/report/format.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace reuleaux::cli {
namespace {

using namespace reuleaux::report;

namespace fs = std::filesystem;
using nlohmann::json;

/// The files under `paths`: a folder's supported files, recursively, in order, except .txt (read
/// when named, but in folders mostly prose), counted in `skipped_txt`.
std::vector<std::string> collect(const std::vector<std::string>& paths, std::vector<std::string>& missing, std::size_t& skipped_txt) {
  std::vector<std::string> files;
  for (const auto& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> found;
      for (auto it = fs::recursive_directory_iterator(p, fs::directory_options::skip_permission_denied, ec); it != fs::recursive_directory_iterator();
           it.increment(ec)) {
        if (ec) break;
        const std::string name = it->path().string();
        if (!it->is_regular_file(ec) || !pipeline::is_supported(name)) continue;
        if (io::extension_of(name) == "txt")
          ++skipped_txt;
        else
          found.push_back(name);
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

Eigen::Vector3d v3(const json& a) {
  return a.is_array() && a.size() == 3 ? Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>())
                                       : Eigen::Vector3d::Constant(std::nan(""));
}
double number(const json& j, const char* key) { return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan(""); }

/// A label (meshes/labels.json, or ../shared/data/labels.json with "axis_point"/"axis_dir") as a
/// Truth; what it does not give is NaN, so it is not compared.
shapes::Truth truth_of(const json& label, double default_size) {
  shapes::Truth t;
  t.pair = lower_pair_named(label.value("class", std::string()));
  t.axis_direction = label.contains("axis") ? v3(label["axis"]["direction"]) : v3(label.value("axis_dir", json()));
  t.axis_point = label.contains("axis") ? v3(label["axis"]["point"]) : v3(label.value("axis_point", json()));
  t.pitch = number(label, "pitch"), t.radius = number(label, "radius");
  t.direction = v3(label.value("direction", json())), t.center = v3(label.value("center", json()));
  t.normal = v3(label.value("normal", json())), t.point = v3(label.value("point", json()));
  t.size = label.contains("size") ? label["size"].get<double>() : default_size;
  return t;
}

/// The symmetry of a result object, as far as the comparison reads it.
Symmetry symmetry_of(const json& s) {
  Symmetry y;
  y.pair = lower_pair_named(s.value("class", std::string()));
  if (s.contains("axis")) y.axis_point = v3(s["axis"]["point"]), y.axis_direction = v3(s["axis"]["direction"]);
  y.pitch = s.value("pitch", 0.0), y.radius = s.value("radius", 0.0);
  if (s.contains("direction")) y.direction = v3(s["direction"]);
  if (s.contains("center")) y.center = v3(s["center"]);
  if (s.contains("normal")) y.normal = v3(s["normal"]), y.point = v3(s["point"]);
  return y;
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

}  // namespace

std::string csv_header() { return "file,ok,class,dof,axis_px,axis_py,axis_pz,axis_dx,axis_dy,axis_dz,pitch,radius,margin,grippable,error\n"; }

std::string csv_line(const json& j) {
  const report::AnalysisSummary s = report::summary_of(j);
  std::ostringstream csv;
  csv << csv_escape(s.file) << ',' << (s.ok ? "true" : "false") << ',';
  if (s.ok) {
    auto number = [](const std::optional<double>& x) { return x ? std::to_string(*x) : std::string(); };
    csv << s.pair_class << ',' << (s.dof ? std::to_string(*s.dof) : std::string());
    for (int k = 0; k < 3; ++k) csv << ',' << (s.axis_point ? std::to_string((*s.axis_point)[std::size_t(k)]) : "");
    for (int k = 0; k < 3; ++k) csv << ',' << (s.axis_direction ? std::to_string((*s.axis_direction)[std::size_t(k)]) : "");
    csv << ',' << number(s.pitch) << ',' << number(s.radius) << ',';
    if (s.margin) csv << *s.margin;
    csv << ',' << (s.grippable ? (*s.grippable ? "true" : "false") : "") << ",\n";
  } else {
    csv << ",,,,,,,,,,,,," << csv_escape(s.error) << '\n';
  }
  return csv.str();
}

std::string compare_with_label(const json& r, const json& label) {
  if (!r.value("ok", false)) return "failed: " + r.value("error", std::string("?"));
  const json& s = r["symmetry"];
  const shapes::Truth truth = truth_of(label, 2 * r["frame"].value("scale", 1.0));
  const shapes::Errors e = shapes::compare(truth, symmetry_of(s));
  if (!e.class_ok) return "class " + s.value("class", std::string()) + ", expected " + label.value("class", std::string());
  std::string diff;
  auto note = [&](const std::string& what, double value, double limit) {
    if (!(value <= limit)) diff += (diff.empty() ? "" : "; ") + what + " " + std::to_string(value);
  };
  note("axis angle (deg)", e.axis_deg, 2.0);
  note("offset (of size)", e.offset, 0.02);
  note("pitch error (relative)", e.pitch, 0.05);
  note("radius error (relative)", e.radius, 0.05);
  return diff;
}

int run_batch(const BatchOptions& b, const pipeline::PipelineOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> missing;
  std::size_t skipped_txt = 0;
  std::vector<std::string> files = collect(b.paths, missing, skipped_txt);
  if (skipped_txt > 0 && !b.quiet)
    std::fprintf(stderr, "reuleaux batch: %zu .txt file%s in the folders left out (often prose; name a .txt file to analyse it as points)\n",
                 skipped_txt, skipped_txt == 1 ? "" : "s");

  if (b.shards > 1) {
    std::vector<std::string> mine;
    for (const auto& f : files)
      if (store::shard_of(f, b.shards) == b.shard) mine.push_back(f);
    files.swap(mine);
  }

  std::map<std::string, json> previous;
  std::set<std::string> done;
  if (b.resume && !b.out.empty()) done = read_done(b.out, b.retry_failed, previous);
  std::unique_ptr<store::Store> db;
  store::BatchPlan plan;
  std::size_t skipped = 0;
  if (!b.db.empty()) {
    try {
      db = store::open(b.db, store::Access::write);
      plan = store::plan_batch(*db, files, b.retry_failed, spatial::threads(), previous);
    } catch (const std::exception& e) {
      std::cerr << "reuleaux batch: " << e.what() << "\n";
      return 2;
    }
    skipped = plan.resumed + plan.reused;
  } else {
    for (const auto& f : files) {
      if (done.count(file_key(f)))
        ++skipped;
      else
        plan.todo.push_back(f);
    }
  }
  const std::vector<std::string>& todo = plan.todo;
  // A resumed file from a store carries only its summary; what needs the whole object reads it.
  auto full = [&](const std::string& file, const json& j) {
    if (!db || j.contains("schema")) return j;
    const auto r = db->by_path(file);
    return r ? json::parse(r->json) : j;
  };
  std::string store_error;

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
  std::string page_dir;
  if (!b.html.empty()) {
    page_dir = fs::path(b.html).parent_path().string();
    if (page_dir.empty()) page_dir = ".";
    std::error_code ec;
    fs::create_directories(page_dir, ec);
    const std::string err = ec ? page_dir + ": " + ec.message()
                               : report::write_file((fs::path(page_dir) / report::kViewerScriptsName).string(), report::viewer_scripts());
    if (!err.empty()) {
      std::cerr << "reuleaux batch: cannot write the HTML pages: " << err << "\n";
      return 2;
    }
  }
  pipeline::PipelineOptions run_options = options;
  if (!b.patch_labels.empty()) {
    run_options.patches = true;  // the labels need the segmentation
    std::error_code ec;
    fs::create_directories(b.patch_labels, ec);
    if (ec) {
      std::cerr << "reuleaux batch: cannot write the patch labels: " << b.patch_labels << ": " << ec.message() << "\n";
      return 2;
    }
  }
  run_isolated(
      todo, jobs, b.limits, run_options,
      [&](std::size_t i, const json& j) {
        const std::string line = json_line(j) + "\n";
        if (out.is_open()) {
          out << line;
          out.flush();
        } else if (!db) {
          std::cout << line << std::flush;
        }
        results[todo[i]] = j;
        if (db && store_error.empty()) {
          try {  // the row first, then its copies: a kill in between leaves them to the next run
            const store::Row row = store::row_of(j, plan.todo_sha256[i]);
            db->put(row);
            const auto [from, to] = plan.copies.equal_range(plan.todo_sha256[i]);
            for (auto c = from; c != to && !row.sha256.empty(); ++c) {
              const FileIdentity id = file_identity(c->second);
              const store::Row copy = store::row_for_path(row, c->second, id.size, id.mtime);
              db->put(copy);
              results[c->second] = json::parse(copy.json);
            }
          } catch (const std::exception& e) {
            store_error = e.what();  // said once at the end; the workers' results still go to --out
          }
        }
        ++finished;
        if (b.quiet) return;
        const report::AnalysisSummary sum = report::summary_of(j);
        if (tty) {
          const int width = 30, filled = int(width * finished / std::max<std::size_t>(1, todo.size()));
          std::fprintf(stderr, "\r[%s%s] %zu/%zu %-40.40s", std::string(std::size_t(filled), '#').c_str(),
                       std::string(std::size_t(width - filled), '.').c_str(), finished, todo.size(), fs::path(todo[i]).filename().c_str());
          std::fflush(stderr);
        } else {
          // An error names its file already.
          if (sum.ok)
            std::fprintf(stderr, "%zu/%zu %s: %s\n", finished, todo.size(), todo[i].c_str(), sum.pair_class.c_str());
          else
            std::fprintf(stderr, "%zu/%zu %s\n", finished, todo.size(), sum.error.empty() ? "?" : sum.error.c_str());
        }
      },
      WorkerOutputs{page_dir, b.patch_labels, b.html.empty() ? std::string() : fs::path(b.html).filename().string()});
  if (!b.html.empty()) {
    // The index of everything in the output, this run and the resumed one; a file links to its
    // page when the page is there (resumed files keep theirs from the earlier run).
    std::vector<json> rows;
    std::vector<std::string> pages;
    for (const auto& [file, j] : results) {
      rows.push_back(full(file, j));
      const std::string page = report::page_name(file);
      pages.push_back(fs::exists(fs::path(page_dir) / page) ? page : std::string());
    }
    if (const std::string err = report::write_file(b.html, report::index_page(rows, pages)); !err.empty())
      std::cerr << "reuleaux batch: " << err << "\n";
  }
  if (tty && !b.quiet) std::fprintf(stderr, "\n");

  // Summary over everything in the output, this run and the resumed one.
  std::map<std::string, int> per_class;
  int failures = 0;
  std::vector<std::pair<std::string, std::string>> failed;
  for (const auto& [file, j] : results) {
    const report::AnalysisSummary sum = report::summary_of(j);
    if (!sum.ok) {
      ++failures;
      failed.emplace_back(file, sum.error);
    } else {
      per_class[sum.pair_class]++;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "\n%-14s %5s\n", "class", "files");
  for (const auto& [c, n] : per_class) std::fprintf(stderr, "%-14s %5d\n", c.c_str(), n);
  std::fprintf(stderr, "%-14s %5d\n", "failed", failures);
  if (db)
    std::fprintf(stderr,
                 "%zu files (%zu analysed now, %zu already in the store, %zu found there by content, %zu copies of files analysed now) in %.1f s "
                 "with %d jobs\n",
                 results.size(), todo.size(), plan.resumed, plan.reused, plan.copies.size(), secs, jobs);
  else
    std::fprintf(stderr, "%zu files (%zu analysed now, %zu resumed) in %.1f s with %d jobs\n", results.size(), todo.size(), skipped, secs, jobs);
  for (const auto& [f, e] : failed) std::fprintf(stderr, "  failed: %s\n", e.c_str());

  if (!b.csv.empty()) {
    std::ofstream csv(b.csv);
    csv << csv_header();
    for (const auto& [file, j] : results) csv << csv_line(full(file, j));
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
      const std::string diff = compare_with_label(full(file, j), labels[rel]);
      if (diff.empty())
        ++agree;
      else
        std::fprintf(stderr, "  disagrees: %s: %s\n", rel.c_str(), diff.c_str());
    }
    std::fprintf(stderr, "%d of %d labelled files agree with the ground truth\n", agree, compared);
  }
  if (!store_error.empty()) {
    std::cerr << "reuleaux batch: the store stopped taking results: " << store_error << "\n";
    return 2;
  }
  // Disagreements with the labels are reported above; the exit status speaks of failures only.
  return failures > 0 ? 1 : 0;
}

}  // namespace reuleaux::cli
