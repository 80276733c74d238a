// What the two backends share: the table's SQL (one text for both, which SQLite and PostgreSQL
// each accept) and the row's values in column order, so that a column is named in one place.
#pragma once

#include <reuleaux/store/store.hpp>

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace reuleaux::store::detail {

/// The version of the table's layout, kept in the table `reuleaux_store`.
constexpr int kLayout = 1;

extern const char* const kCreate;   ///< CREATE TABLE and INDEX statements, ';'-separated
extern const char* const kColumns;  ///< the column list, in Row order
extern const char* const kUpsert;   ///< INSERT … ON CONFLICT (file, file_bytes) DO UPDATE, $1…$17
constexpr int kColumnCount = 17;

using Value = std::variant<std::monostate, std::int64_t, double, std::string>;
/// The row's values for $1…$17; NaN and absent numbers are NULL.
std::vector<Value> values(const Row& row);
/// A row from its columns as text (nullptr for NULL), in kColumns order; booleans may be 't'/'f'
/// (PostgreSQL) or 1/0 (SQLite).
Row row_from_text(const std::vector<const char*>& columns);

/// "SELECT kColumns FROM results WHERE (where) ORDER BY order LIMIT limit", the json column
/// replaced by '' when not wanted.
std::string select(const std::string& where, bool with_json, const std::string& order, std::size_t limit);

/// The identity columns (file, file_bytes) of a path: what a JSON line shows of the name, and the
/// exact bytes percent-encoded when they are not UTF-8.
std::pair<std::string, std::string> identity(const std::string& path);

std::unique_ptr<Store> open_sqlite(const std::string& path, Access access);
std::unique_ptr<Store> open_postgres(const std::string& uri, Access access);

/// Now, as ISO 8601 UTC, and this machine's name: the provenance columns.
std::string utc_now();
std::string host_name();

}  // namespace reuleaux::store::detail
