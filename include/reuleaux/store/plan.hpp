// What a batch into a store has left to do: the files the store has already (by path, size and
// time, or by content under another path), and the rest, each distinct content once.
#pragma once

#include <reuleaux/store/store.hpp>

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace reuleaux::store {

/// Those the store has under the same path, size and modification time are done (`resumed`);
/// those whose content it has under another path (moved, renamed or copied) get that analysis
/// filed under their own path (`reused`); the rest are to be analysed (`todo`, with their content
/// hashes), each distinct content once, the later copies filed when the first is done (`copies`).
struct BatchPlan {
  std::vector<std::string> todo, todo_sha256;
  std::multimap<std::string, std::string> copies;  ///< content hash → paths waiting for its analysis
  std::size_t resumed = 0, reused = 0;
};

/// The plan for `files`; `results` receives what the store gives for the files done (a summary for
/// the resumed, the whole object for the reused) and `db` the reused files' rows. A failed result
/// counts as done unless `retry_failed`. The new files are hashed by `threads` threads.
BatchPlan plan_batch(Store& db, const std::vector<std::string>& files, bool retry_failed, int threads,
                     std::map<std::string, nlohmann::json>& results);

}  // namespace reuleaux::store
