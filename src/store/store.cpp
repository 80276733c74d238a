#include <reuleaux/store/sha256.hpp>
#include <reuleaux/store/store.hpp>

#include <reuleaux/report/schema.hpp>
#include <reuleaux/util/text.hpp>

#include "backend.hpp"

#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <tuple>
#include <unistd.h>

namespace reuleaux::store {
namespace detail {

// BIGINT and DOUBLE PRECISION: SQLite gives them integer and real affinity by their names
// (sqlite.org/datatype3.html, 3.1), PostgreSQL 64-bit integers and doubles. BOOLEAN is numeric in
// SQLite, where TRUE and FALSE are 1 and 0, so `ok = true` and `not ok` read the same in both.
const char* const kCreate =
    "CREATE TABLE IF NOT EXISTS results ("
    " file TEXT NOT NULL, file_bytes TEXT NOT NULL DEFAULT '', sha256 TEXT NOT NULL, size BIGINT, mtime BIGINT,"
    " ok BOOLEAN NOT NULL, class TEXT, dof INTEGER, margin DOUBLE PRECISION, pitch DOUBLE PRECISION,"
    " radius DOUBLE PRECISION, grippable BOOLEAN, error TEXT, json TEXT NOT NULL, schema TEXT NOT NULL,"
    " analysed_at TEXT, host TEXT, PRIMARY KEY (file, file_bytes));"
    "CREATE INDEX IF NOT EXISTS results_sha256 ON results (sha256);"
    "CREATE TABLE IF NOT EXISTS reuleaux_store (layout INTEGER NOT NULL)";

const char* const kColumns =
    "file, file_bytes, sha256, size, mtime, ok, class, dof, margin, pitch, radius, grippable, error, json, schema, analysed_at, host";

const char* const kUpsert =
    "INSERT INTO results (file, file_bytes, sha256, size, mtime, ok, class, dof, margin, pitch, radius, grippable, error, json,"
    " schema, analysed_at, host) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15, $16, $17)"
    " ON CONFLICT (file, file_bytes) DO UPDATE SET sha256 = excluded.sha256, size = excluded.size, mtime = excluded.mtime,"
    " ok = excluded.ok, class = excluded.class, dof = excluded.dof, margin = excluded.margin, pitch = excluded.pitch,"
    " radius = excluded.radius, grippable = excluded.grippable, error = excluded.error, json = excluded.json,"
    " schema = excluded.schema, analysed_at = excluded.analysed_at, host = excluded.host";

std::vector<Value> values(const Row& r) {
  auto number = [](double x) { return std::isfinite(x) ? Value(x) : Value(); };
  auto flag = [](int x) { return x < 0 ? Value() : Value(std::int64_t(x)); };
  auto text_or_null = [](const std::string& s) { return s.empty() ? Value() : Value(s); };
  return {r.file,      r.file_bytes,     r.sha256,        std::int64_t(r.size), r.mtime,           std::int64_t(r.ok),    text_or_null(r.pair_class),
          flag(r.dof), number(r.margin), number(r.pitch), number(r.radius),     flag(r.grippable), text_or_null(r.error), r.json,
          r.schema,    r.analysed_at,    r.host};
}

Row row_from_text(const std::vector<const char*>& c) {
  auto text = [&](int i) { return c[std::size_t(i)] ? std::string(c[std::size_t(i)]) : std::string(); };
  auto real = [&](int i) { return c[std::size_t(i)] ? std::strtod(c[std::size_t(i)], nullptr) : std::nan(""); };
  auto integer = [&](int i) { return c[std::size_t(i)] ? std::strtoll(c[std::size_t(i)], nullptr, 10) : -1; };
  auto boolean = [&](int i) {
    const char* s = c[std::size_t(i)];
    return s ? int(s[0] == 't' || s[0] == 'T' || s[0] == '1') : -1;
  };
  Row r;
  r.file = text(0), r.file_bytes = text(1), r.sha256 = text(2);
  r.size = std::uint64_t(std::max(0LL, integer(3))), r.mtime = integer(4), r.ok = boolean(5) == 1;
  r.pair_class = text(6), r.dof = int(integer(7)), r.margin = real(8), r.pitch = real(9), r.radius = real(10);
  r.grippable = boolean(11), r.error = text(12), r.json = text(13), r.schema = text(14), r.analysed_at = text(15), r.host = text(16);
  return r;
}

std::string select(const std::string& where, bool with_json, const std::string& order, std::size_t limit) {
  std::string columns = kColumns;
  if (!with_json) columns.replace(columns.find("json"), 4, "'' AS json");
  return "SELECT " + columns + " FROM results" + (where.empty() ? std::string() : " WHERE (" + where + ")") + " ORDER BY " + order +
         (limit ? " LIMIT " + std::to_string(limit) : std::string());
}

std::pair<std::string, std::string> identity(const std::string& path) {
  using nlohmann::json;
  const bool utf8 = util::valid_utf8(path);
  return {utf8 ? path : json::parse(report::json_line(json(path))).get<std::string>(), utf8 ? std::string() : util::percent_encoded(path)};
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "";
  return util::valid_utf8(buf) ? buf : util::percent_encoded(buf);
}

}  // namespace detail

std::string Row::path() const { return file_bytes.empty() ? file : util::percent_decoded(file_bytes); }

void Store::each(const std::string& where, bool with_json, const std::function<void(Row&&)>& row) { rows(where, {}, with_json, Order::file, 0, row); }

std::optional<Row> Store::by_hash(const std::string& sha256) {
  std::optional<Row> found;
  rows("sha256 = $1", {sha256}, true, Order::best_first, 1, [&](Row&& r) { found = std::move(r); });
  return found;
}

std::optional<Row> Store::by_path(const std::string& path) {
  const auto [file, file_bytes] = detail::identity(path);
  std::optional<Row> found;
  rows("file = $1 AND file_bytes = $2", {file, file_bytes}, true, Order::file, 1, [&](Row&& r) { found = std::move(r); });
  return found;
}

namespace {

using nlohmann::json;

/// The identity fields of a result object and its row, for a path.
void set_identity(json& j, Row& r, const std::string& path, std::uint64_t size, std::int64_t mtime, bool stat_ok) {
  report::set_file_fields(j, path, report::FileIdentity{size, mtime, stat_ok});
  std::tie(r.file, r.file_bytes) = detail::identity(path);
  r.size = size, r.mtime = mtime;
}

}  // namespace

Row row_of(const json& j, const std::string& sha256) {
  Row r;
  const std::string path = report::file_of(j);
  json copy = j;
  set_identity(copy, r, path, j.value("file_size", std::uint64_t(0)), j.value("file_mtime", std::int64_t(0)), j.contains("file_size"));
  r.sha256 = sha256;
  const report::AnalysisSummary sum = report::summary_of(j);
  r.ok = sum.ok;
  r.schema = sum.schema;
  r.error = sum.error;
  r.pair_class = sum.pair_class;
  r.dof = sum.dof.value_or(-1);
  const double nan = std::nan("");
  r.margin = sum.margin.value_or(nan), r.pitch = sum.pitch.value_or(nan), r.radius = sum.radius.value_or(nan);
  if (sum.grippable) r.grippable = *sum.grippable ? 1 : 0;
  r.json = report::json_line(copy);
  r.analysed_at = detail::utc_now(), r.host = detail::host_name();
  return r;
}

Row row_for_path(const Row& analysed, const std::string& path, std::uint64_t size, std::int64_t mtime) {
  Row r = analysed;
  json j = json::parse(analysed.json);
  set_identity(j, r, path, size, mtime, true);
  r.json = report::json_line(j);
  return r;
}

std::unique_ptr<Store> open(const std::string& target, Access access) {
  if (target.empty()) throw std::runtime_error("no store named (give an SQLite file or a postgresql:// address)");
  const bool postgres = target.rfind("postgresql://", 0) == 0 || target.rfind("postgres://", 0) == 0;
  return postgres ? detail::open_postgres(target, access) : detail::open_sqlite(target, access);
}

unsigned shard_of(const std::string& path, unsigned count) {
  const std::string h = sha256_hex(path);
  return unsigned(std::stoull(h.substr(0, 16), nullptr, 16) % count);
}

std::pair<unsigned, unsigned> parse_shard(const std::string& spec) {
  const auto slash = spec.find('/');
  auto digits = [](const std::string& s) { return !s.empty() && s.size() < 10 && s.find_first_not_of("0123456789") == std::string::npos; };
  if (slash == std::string::npos || !digits(spec.substr(0, slash)) || !digits(spec.substr(slash + 1)))
    throw std::invalid_argument("a shard is I/N with whole numbers, as in 0/4 (got '" + spec + "')");
  const unsigned i = unsigned(std::stoul(spec.substr(0, slash))), n = unsigned(std::stoul(spec.substr(slash + 1)));
  if (n == 0) throw std::invalid_argument("shard " + spec + ": N, the number of shards, must be 1 or more");
  if (i >= n) throw std::invalid_argument("shard " + spec + ": I counts from 0 and must be below N (Slurm: --array=0-" + std::to_string(n - 1) + ")");
  return {i, n};
}

}  // namespace reuleaux::store
