#include "store_commands.hpp"

#include "batch.hpp"

#include <reuleaux/report/format.hpp>
#include <reuleaux/store/sha256.hpp>
#include <reuleaux/store/store.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

namespace reuleaux::cli {
namespace {

using nlohmann::json;

const char* kColumnsHelp =
    "Columns: file, file_bytes, sha256, size (bytes), mtime (Unix s), ok, class, dof, margin (rad), pitch (length per turn),\n"
    "radius, grippable, error, json (the whole result), schema, analysed_at (UTC), host. The json column can be read with\n"
    "SQLite's json_extract(json, '$.symmetry.axis.direction[2]') or PostgreSQL's json::json #>> '{symmetry,axis,direction,2}'.";

/// Standard output or the named file; says why when it cannot be opened.
struct Output {
  explicit Output(const std::string& path) {
    if (!path.empty()) file.open(path, std::ios::binary | std::ios::trunc);
  }
  bool ok() const { return !file.is_open() || file.good(); }
  std::ostream& stream() { return file.is_open() ? static_cast<std::ostream&>(file) : std::cout; }
  std::ofstream file;
};

int store_failure(const std::string& command, const std::exception& e) {
  std::cerr << "reuleaux " << command << ": " << e.what() << "\n";
  return 2;
}

std::string number(double x) {
  if (!std::isfinite(x)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace

void add_store_commands(CLI::App& app, StoreCommandOptions& q, StoreCommandOptions& e, StoreCommandOptions& m) {
  auto* query = app.add_subcommand("query", "Select results from a store (`batch --db`) by an SQL condition");
  query->add_option("DB", q.db, "The store: an SQLite file, or a postgresql://user@host/database address")->required();
  query->add_option("--where", q.where, "An SQL condition over the columns below, e.g. \"class = 'helical' and margin < 0.01\"");
  auto* as_json = query->add_flag("--json", q.json, "A JSON array of the whole result objects (schema reuleaux/analysis-1)");
  query->add_flag("--csv", q.csv, "The CSV summary `batch --csv` writes")->excludes(as_json);
  query->add_option("--out", q.out, "Write here instead of standard output");
  query->footer(std::string("Without --json or --csv, a table of file, class, dof, margin, pitch and error.\nThe store is opened read-only: a "
                            "condition cannot change it.\n") +
                kColumnsHelp +
                "\nExamples:\n  reuleaux query results.sqlite --where \"class = 'helical' and margin < 0.01\"\n"
                "  reuleaux query results.sqlite --where \"not ok\" --csv --out failures.csv\n"
                "  reuleaux query postgresql://scans@db/parts --where \"grippable = false\" --json\n"
                "Exit status: 0 done (also when nothing matched), 2 the store or the condition is wrong.");

  auto* exported = app.add_subcommand("export", "Write a store's results as JSON lines, the file `batch --out` writes");
  exported->add_option("DB", e.db, "The store: an SQLite file or a postgresql:// address")->required();
  exported->add_flag("--jsonl", e.jsonl, "JSON lines, one result object a line (the default and only format)");
  exported->add_option("--where", e.where, "Only the rows where this SQL condition holds");
  exported->add_option("--out", e.out, "Write here instead of standard output");
  exported->footer(
      "Rows come in file order. `reuleaux merge DB results.jsonl` reads such a file back into a store.\n"
      "Example:\n  reuleaux export results.sqlite --jsonl --out results.jsonl");

  auto* merge = app.add_subcommand("merge", "Copy the results of other stores or of JSON-lines files into a store");
  merge->add_option("DB", m.db, "The store written (created when missing): an SQLite file or a postgresql:// address")->required();
  merge
      ->add_option("SOURCE", m.sources, "Stores (SQLite files, postgresql:// addresses) or JSON-lines files (.jsonl, from `batch --out` or `export`)")
      ->required();
  merge->footer(
      "A file already in DB is replaced by the source's row; with several sources, the last one named wins.\n"
      "Rows read from JSON lines get their content hash from the file when it is still there ('' when not), so a\n"
      "later `batch --db` finds them by content.\n"
      "Example (the shards of a Slurm array on a shared disk):\n  reuleaux merge results.sqlite results.shard-*.sqlite\n"
      "Exit status: 0 merged, 1 a source held no result object (neither a store nor JSON lines of results), 2 a store could not\n"
      "be opened or written.");
}

int run_query(const StoreCommandOptions& o) {
  Output out(o.out);
  if (!out.ok()) return std::cerr << "reuleaux query: cannot write " << o.out << "\n", 2;
  std::ostream& os = out.stream();
  std::size_t count = 0;
  try {
    const auto db = store::open(o.db, store::Access::read);
    // The header goes out with the first row (or after the last, when there is none), so that a
    // condition the database refuses gives its error alone.
    bool begun = false;
    auto begin = [&] {
      if (begun) return;
      begun = true;
      if (o.json) os << "[";
      if (o.csv) os << csv_header();
      if (!o.json && !o.csv) {
        char line[160];
        std::snprintf(line, sizeof line, "%-48s %-12s %3s %10s %10s  %s\n", "file", "class", "dof", "margin", "pitch", "error");
        os << line;
      }
    };
    db->each(o.where, o.json || o.csv, [&](store::Row&& r) {
      begin();
      if (o.json)
        os << (count ? ",\n" : "\n") << r.json;
      else if (o.csv)
        os << csv_line(json::parse(r.json));
      else {
        char line[512];
        std::snprintf(line, sizeof line, "%-48s %-12s %3s %10s %10s  %s\n", r.file.c_str(), r.ok ? r.pair_class.c_str() : "(failed)",
                      r.dof >= 0 ? std::to_string(r.dof).c_str() : "", number(r.margin).c_str(), number(r.pitch).c_str(), r.error.c_str());
        os << line;
      }
      ++count;
    });
    begin();
    if (o.json) os << (count ? "\n]\n" : "]\n");
  } catch (const std::exception& e) {
    return store_failure("query", e);
  }
  if (!o.json && !o.csv) std::cerr << count << " row" << (count == 1 ? "" : "s") << "\n";
  return 0;
}

int run_export(const StoreCommandOptions& o) {
  Output out(o.out);
  if (!out.ok()) return std::cerr << "reuleaux export: cannot write " << o.out << "\n", 2;
  try {
    const auto db = store::open(o.db, store::Access::read);
    db->each(o.where, true, [&](store::Row&& r) { out.stream() << r.json << "\n"; });
  } catch (const std::exception& e) {
    return store_failure("export", e);
  }
  out.stream().flush();
  return out.stream().good() ? 0 : 2;
}

int run_merge(const StoreCommandOptions& o) {
  std::size_t rows = 0;
  std::vector<std::string> empty_sources;  // sources that gave no row and had lines that were not results
  try {
    const auto db = store::open(o.db, store::Access::write);
    for (const std::string& source : o.sources) {
      std::size_t from_source = 0, skipped = 0;
      const bool jsonl = source.size() > 6 && source.compare(source.size() - 6, 6, ".jsonl") == 0;
      if (jsonl) {
        std::ifstream in(source, std::ios::binary);
        if (!in) throw std::runtime_error(source + ": cannot read");
        std::string line;
        for (std::size_t number = 1; std::getline(in, line); ++number) {
          if (line.empty()) continue;
          json j;
          try {
            j = json::parse(line);
          } catch (const std::exception&) {
            std::cerr << "reuleaux merge: " << source << ":" << number << ": not a JSON object, skipped\n";
            ++skipped;
            continue;
          }
          if (!j.is_object() || !j.contains("file") || !j.contains("schema")) {
            std::cerr << "reuleaux merge: " << source << ":" << number << ": not a result object, skipped\n";
            ++skipped;
            continue;
          }
          db->put(store::row_of(j, store::sha256_of_file(report::file_of(j)).value_or("")));
          ++from_source;
        }
      } else {
        const auto src = store::open(source, store::Access::read);
        src->each("", true, [&](store::Row&& r) {
          db->put(r);
          ++from_source;
        });
      }
      std::fprintf(stderr, "%s: %zu rows\n", source.c_str(), from_source);
      if (from_source == 0 && skipped > 0) empty_sources.push_back(source);
      rows += from_source;
    }
    std::fprintf(stderr, "%zu rows merged into %s\n", rows, db->name().c_str());
  } catch (const std::exception& e) {
    return store_failure("merge", e);
  }
  for (const std::string& s : empty_sources)
    std::cerr << "reuleaux merge: " << s << ": no result object in it (neither a store nor JSON lines of results)\n";
  return empty_sources.empty() ? 0 : 1;
}

}  // namespace reuleaux::cli
