// The results store: one row per analysed file, in SQLite (the default, embedded) or PostgreSQL
// (`postgresql://…`, for many machines). Both hold the same table and answer the same SQL:
//
//   results(file, file_bytes, sha256, size, mtime, ok, class, dof, margin, pitch, radius,
//           grippable, error, json, schema, analysed_at, host)   primary key (file, file_bytes)
//
// `file` is the path as given (bytes that are not UTF-8 replaced by U+FFFD, as in the JSON);
// `file_bytes` is the exact path percent-encoded when it is not UTF-8, else ''. `json` is the
// whole result object (schema reuleaux/analysis-1), the line `batch --out` writes; the other
// columns repeat what queries filter on. The backends live in their own files (sqlite_store.cpp,
// postgres_store.cpp) behind this header, which names neither library.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace reuleaux::store {

/// One row of `results`. Numbers a result does not have (margin of a failure, pitch of a plane)
/// are NaN here and NULL in the table; `dof` and `grippable` are -1 when absent.
struct Row {
  std::string file, file_bytes;
  std::string sha256;  ///< of the content, hex; '' when the file could not be read
  std::uint64_t size = 0;
  std::int64_t mtime = 0;  ///< Unix seconds, UTC
  bool ok = false;
  std::string pair_class;  ///< column `class`: the lower pair, "none", or '' for a failure
  int dof = -1;
  double margin = std::numeric_limits<double>::quiet_NaN();
  double pitch = std::numeric_limits<double>::quiet_NaN();
  double radius = std::numeric_limits<double>::quiet_NaN();
  int grippable = -1;  ///< 1, 0, or -1 when not decided
  std::string error;
  std::string json;         ///< the result object, one line of JSON
  std::string schema;       ///< the object's own schema field
  std::string analysed_at;  ///< ISO 8601 UTC, when the row was written
  std::string host;         ///< the machine that wrote it

  /// The path's exact bytes (file_bytes decoded, or file).
  std::string path() const;
};

/// The row of a result object (as report::to_json makes it) and the content hash of its file.
/// The object's `file`, `file_bytes`, `file_size` and `file_mtime` fill the identity columns.
Row row_of(const nlohmann::json& result, const std::string& sha256);

/// The same analysis filed under another path (a copy or a moved file): the object's and the
/// row's identity fields are replaced, the rest is kept as it was.
Row row_for_path(const Row& analysed, const std::string& path, std::uint64_t size, std::int64_t mtime);

enum class Access { read, write };

class Store {
 public:
  virtual ~Store() = default;
  /// Inserts the row, or replaces the row of the same file. Durable when it returns: a process
  /// killed afterwards does not lose it. Safe from several processes at once.
  virtual void put(const Row& row) = 0;
  /// Rows matching an SQL condition over the columns above ('' for all), in file order, one at a
  /// time. With `with_json` false the json column is left empty (resume reads only identities).
  void each(const std::string& where, bool with_json, const std::function<void(Row&&)>& row);
  /// A row with this content hash, when the store has one (a successful one first, then the newest).
  std::optional<Row> by_hash(const std::string& sha256);
  /// The row of one path (its exact bytes).
  std::optional<Row> by_path(const std::string& path);
  /// What the store is, for messages: the file name or the server address without password.
  virtual std::string name() const = 0;

 protected:
  enum class Order { file, best_first };
  /// The backend's one query: rows where `where` holds, with $1, $2, … bound to `params` (text),
  /// in the given order, at most `limit` of them (0: all).
  virtual void rows(const std::string& where, const std::vector<std::string>& params, bool with_json, Order order, std::size_t limit,
                    const std::function<void(Row&&)>& row) = 0;
};

/// Opens a store: `postgresql://…` or `postgres://…` (a libpq connection URI) is a PostgreSQL
/// database, anything else an SQLite file. Writing creates the table when missing; reading
/// refuses to change anything (a --where cannot write). Throws std::runtime_error naming the
/// store and the cause.
std::unique_ptr<Store> open(const std::string& target, Access access);

/// The shard (0 ≤ shard < count) a path belongs to: the first 8 bytes of SHA-256 of its bytes,
/// modulo count. The same path lands in the same shard on every machine and in every run.
unsigned shard_of(const std::string& path, unsigned count);

/// "I/N" → {I, N}, with 0 ≤ I < N; throws std::invalid_argument with the reason.
std::pair<unsigned, unsigned> parse_shard(const std::string& spec);

}  // namespace reuleaux::store
