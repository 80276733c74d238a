// The PostgreSQL backend, through libpq: one database that every machine of a cluster writes.
//
// Each put is one INSERT … ON CONFLICT in autocommit, which PostgreSQL makes durable before it
// answers (synchronous_commit on, the default) and which concurrent writers may run at once:
// conflicting rows are serialised by the primary key (postgresql.org/docs/15/sql-insert.html,
// "ON CONFLICT DO UPDATE guarantees an atomic INSERT or UPDATE outcome"). The table is created
// under an advisory lock, since CREATE TABLE IF NOT EXISTS races with itself.
#include "backend.hpp"

#include <libpq-fe.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace reuleaux::store::detail {
namespace {

using Result = std::unique_ptr<PGresult, void (*)(PGresult*)>;

/// The address without its password, for messages.
std::string without_password(const std::string& uri) {
  const auto scheme = uri.find("://");
  const auto at = uri.find('@', scheme + 3);
  if (scheme == std::string::npos || at == std::string::npos) return uri;
  const auto colon = uri.find(':', scheme + 3);
  if (colon == std::string::npos || colon > at) return uri;
  return uri.substr(0, colon + 1) + "***" + uri.substr(at);
}

std::string trimmed(const char* message) {
  std::string s = message ? message : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string text_of(const Value& v, bool& null) {
  null = false;
  if (const auto* x = std::get_if<std::int64_t>(&v)) return std::to_string(*x);
  if (const auto* d = std::get_if<double>(&v)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", *d);
    return buf;
  }
  if (const auto* t = std::get_if<std::string>(&v)) return *t;
  null = true;
  return {};
}

class PostgresStore final : public Store {
 public:
  PostgresStore(const std::string& uri, Access access)
      : name_(without_password(uri)), connection_(PQconnectdb(uri.c_str()), PQfinish) {
    // The holder finishes the connection, also when a step below throws.
    if (!conn() || PQstatus(conn()) != CONNECTION_OK)
      throw std::runtime_error(name_ + ": cannot connect (" + (conn() ? trimmed(PQerrorMessage(conn())) : std::string("out of memory")) + ")");
    PQsetClientEncoding(conn(), "UTF8");
    exec("SET client_min_messages = warning", {});  // no NOTICE for a table that exists
    if (access == Access::write) {
      exec("BEGIN", {});
      exec("SELECT pg_advisory_xact_lock(7413010)", {});  // any fixed number: the table's creation lock
      std::string statements = kCreate;
      for (std::size_t start = 0; start < statements.size();) {
        const std::size_t end = std::min(statements.find(';', start), statements.size());
        exec(statements.substr(start, end - start), {});
        start = end + 1;
      }
      exec("INSERT INTO reuleaux_store (layout) SELECT " + std::to_string(kLayout) + " WHERE NOT EXISTS (SELECT 1 FROM reuleaux_store)", {});
      exec("COMMIT", {});
    } else {
      exec("SET default_transaction_read_only = on", {});
    }
    const Result r = exec("SELECT max(layout) FROM reuleaux_store", {});
    const int layout = PQgetisnull(r.get(), 0, 0) ? 0 : std::atoi(PQgetvalue(r.get(), 0, 0));
    if (layout != kLayout)
      throw std::runtime_error(name_ + ": a store of layout " + std::to_string(layout) + ", this program reads layout " + std::to_string(kLayout));
  }

  void put(const Row& row) override {
    std::vector<std::string> text;
    std::vector<bool> null;
    for (const Value& v : values(row)) {
      bool is_null;
      text.push_back(text_of(v, is_null));
      null.push_back(is_null);
    }
    exec(kUpsert, text, &null);
  }

  std::string name() const override { return name_; }

 protected:
  void rows(const std::string& where, const std::vector<std::string>& params, bool with_json, Order order, std::size_t limit,
            const std::function<void(Row&&)>& fn) override {
    // COLLATE "C": byte order, as SQLite sorts, whatever the database's locale.
    const std::string sql = select(where, with_json, order == Order::file ? "file COLLATE \"C\", file_bytes COLLATE \"C\"" : "ok DESC, analysed_at DESC", limit);
    std::vector<const char*> p;
    for (const auto& s : params) p.push_back(s.c_str());
    if (!PQsendQueryParams(conn(), sql.c_str(), int(p.size()), nullptr, p.data(), nullptr, nullptr, 0))
      throw std::runtime_error(name_ + ": query failed: " + trimmed(PQerrorMessage(conn())));
    PQsetSingleRowMode(conn());  // a row at a time: an export of a million rows is not held at once
    std::string error;
    for (;;) {
      const Result r(PQgetResult(conn()), PQclear);
      if (!r) break;
      const ExecStatusType status = PQresultStatus(r.get());
      if (status == PGRES_SINGLE_TUPLE) {
        std::vector<const char*> c(kColumnCount, nullptr);
        for (int i = 0; i < kColumnCount; ++i)
          if (!PQgetisnull(r.get(), 0, i)) c[std::size_t(i)] = PQgetvalue(r.get(), 0, i);
        if (error.empty()) fn(row_from_text(c));
      } else if (status != PGRES_TUPLES_OK && error.empty()) {
        error = trimmed(PQresultErrorMessage(r.get()));
      }
    }
    if (!error.empty()) throw std::runtime_error(name_ + ": query failed: " + error);
  }

 private:
  Result exec(const std::string& sql, const std::vector<std::string>& params, const std::vector<bool>* null = nullptr) {
    std::vector<const char*> p;
    for (std::size_t i = 0; i < params.size(); ++i) p.push_back(null && (*null)[i] ? nullptr : params[i].c_str());
    Result r(PQexecParams(conn(), sql.c_str(), int(p.size()), nullptr, p.data(), nullptr, nullptr, 0), PQclear);
    const ExecStatusType status = r ? PQresultStatus(r.get()) : PGRES_FATAL_ERROR;
    if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK)
      throw std::runtime_error(name_ + ": " + trimmed(r ? PQresultErrorMessage(r.get()) : PQerrorMessage(conn())));
    return r;
  }

  std::string name_;
  std::unique_ptr<PGconn, void (*)(PGconn*)> connection_;
  PGconn* conn() const { return connection_.get(); }
};

}  // namespace

std::unique_ptr<Store> open_postgres(const std::string& uri, Access access) { return std::make_unique<PostgresStore>(uri, access); }

}  // namespace reuleaux::store::detail
