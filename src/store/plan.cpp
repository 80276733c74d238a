#include <reuleaux/store/plan.hpp>
#include <reuleaux/store/sha256.hpp>

#include <reuleaux/report/schema.hpp>

#include <algorithm>
#include <atomic>
#include <set>
#include <thread>

namespace reuleaux::store {
namespace {

/// The summary a store's row gives without its JSON (class, ok, error), for the counts.
nlohmann::json row_summary(const Row& r) {
  nlohmann::json j = {{"file", r.file}, {"ok", r.ok}, {"error", r.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.error)}};
  if (r.ok) j["symmetry"] = {{"class", r.pair_class}};
  return j;
}

}  // namespace

BatchPlan plan_batch(Store& db, const std::vector<std::string>& files, bool retry_failed, int threads,
                     std::map<std::string, nlohmann::json>& results) {
  std::map<std::string, Row> known;  // by exact path
  db.each("", false, [&](Row&& r) {
    const std::string path = r.path();
    known.emplace(path, std::move(r));
  });
  BatchPlan plan;
  std::vector<std::string> unknown;
  std::vector<report::FileIdentity> ids;
  for (const std::string& f : files) {
    const report::FileIdentity id = report::file_identity(f);
    const auto k = known.find(f);
    if (id.ok && k != known.end() && k->second.size == id.size && k->second.mtime == id.mtime && (k->second.ok || !retry_failed)) {
      ++plan.resumed;
      results[f] = row_summary(k->second);
    } else {
      unknown.push_back(f);
      ids.push_back(id);
    }
  }
  // Hashing reads every new file once; the reading is shared by threads (none runs when the
  // workers are forked).
  std::vector<std::string> sha(unknown.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < unknown.size();) sha[i] = sha256_of_file(unknown[i]).value_or("");
    });
  for (auto& t : pool) t.join();
  std::set<std::string> in_this_run;
  for (std::size_t i = 0; i < unknown.size(); ++i) {
    const std::string& f = unknown[i];
    if (sha[i].empty()) {  // unreadable: the analysis reports why
      plan.todo.push_back(f), plan.todo_sha256.push_back("");
    } else if (in_this_run.count(sha[i])) {
      plan.copies.emplace(sha[i], f);
    } else if (const auto r = db.by_hash(sha[i]); r && (r->ok || !retry_failed) && ids[i].ok) {
      const Row copy = row_for_path(*r, f, ids[i].size, ids[i].mtime);
      db.put(copy);
      results[f] = nlohmann::json::parse(copy.json);
      ++plan.reused;
    } else {
      in_this_run.insert(sha[i]);
      plan.todo.push_back(f), plan.todo_sha256.push_back(sha[i]);
    }
  }
  return plan;
}

}  // namespace reuleaux::store
