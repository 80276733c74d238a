// reuleaux query, export and merge: reading and joining results stores (SQLite or PostgreSQL).
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace reuleaux::cli {

struct StoreCommandOptions {
  std::string db;
  std::string where;
  bool json = false, csv = false, jsonl = false;
  std::string out;                   ///< default: standard output
  std::vector<std::string> sources;  ///< merge: stores or JSON-lines files
};

void add_store_commands(CLI::App& app, StoreCommandOptions& query, StoreCommandOptions& exported, StoreCommandOptions& merge);
int run_query(const StoreCommandOptions& o);
int run_export(const StoreCommandOptions& o);
int run_merge(const StoreCommandOptions& o);

}  // namespace reuleaux::cli
