// The PostgreSQL backend, through libpq: one database that every machine of a cluster writes.
//
// Each put is one INSERT … ON CONFLICT in autocommit, which PostgreSQL makes durable before it
// answers (synchronous_commit on, the default) and which concurrent writers may run at once:
// conflicting rows are serialised by the primary key (postgresql.org/docs/15/sql-insert.html,
// "ON CONFLICT DO UPDATE guarantees an atomic INSERT or UPDATE outcome"). The table is created
// under an advisory lock, since CREATE TABLE IF NOT EXISTS races with itself.
#include "backend.hpp"

#include <libpq-fe.h>  // declarations only: the library is loaded at run time (pq())

#include <dlfcn.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <type_traits>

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

/// libpq, loaded when the first PostgreSQL store is opened rather than linked: linked, it and the
/// libraries it needs (TLS, Kerberos, LDAP) cost every start of the program about 10 ms of dynamic
/// loading (measured: an empty program 3.4 ms, linked to libpq 13 ms), though most runs never
/// open a database. REULEAUX_LIBPQ names another library file to load instead of libpq.so.5.
struct Libpq {
  decltype(&::PQclear) clear;
  decltype(&::PQconnectdb) connectdb;
  decltype(&::PQerrorMessage) errorMessage;
  decltype(&::PQexecParams) execParams;
  decltype(&::PQfinish) finish;
  decltype(&::PQgetResult) getResult;
  decltype(&::PQgetisnull) getisnull;
  decltype(&::PQgetvalue) getvalue;
  decltype(&::PQresultErrorMessage) resultErrorMessage;
  decltype(&::PQresultStatus) resultStatus;
  decltype(&::PQsendQueryParams) sendQueryParams;
  decltype(&::PQsetClientEncoding) setClientEncoding;
  decltype(&::PQsetSingleRowMode) setSingleRowMode;
  decltype(&::PQstatus) status;
};

const Libpq& pq() {
  static const Libpq lib = [] {
    const char* chosen = std::getenv("REULEAUX_LIBPQ");
    const std::string file = chosen && *chosen ? chosen : "libpq.so.5";
    void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle)
      throw std::runtime_error("PostgreSQL stores need the client library " + file + ", which could not be loaded (" + trimmed(::dlerror()) +
                               "); on Debian: apt install libpq5");
    const auto bind = [&](auto& function, const char* name) {
      void* f = ::dlsym(handle, name);
      if (!f) {
        ::dlclose(handle);
        throw std::runtime_error(file + " has no " + name + ": not a PostgreSQL client library");
      }
      function = reinterpret_cast<std::remove_reference_t<decltype(function)>>(f);
    };
    Libpq l;
    bind(l.clear, "PQclear");
    bind(l.connectdb, "PQconnectdb");
    bind(l.errorMessage, "PQerrorMessage");
    bind(l.execParams, "PQexecParams");
    bind(l.finish, "PQfinish");
    bind(l.getResult, "PQgetResult");
    bind(l.getisnull, "PQgetisnull");
    bind(l.getvalue, "PQgetvalue");
    bind(l.resultErrorMessage, "PQresultErrorMessage");
    bind(l.resultStatus, "PQresultStatus");
    bind(l.sendQueryParams, "PQsendQueryParams");
    bind(l.setClientEncoding, "PQsetClientEncoding");
    bind(l.setSingleRowMode, "PQsetSingleRowMode");
    bind(l.status, "PQstatus");
    return l;  // the handle stays open for the life of the program
  }();
  return lib;
}

class PostgresStore final : public Store {
 public:
  PostgresStore(const std::string& uri, Access access) : name_(without_password(uri)), connection_(pq().connectdb(uri.c_str()), pq().finish) {
    // The holder finishes the connection, also when a step below throws.
    if (!conn() || pq().status(conn()) != CONNECTION_OK)
      throw std::runtime_error(name_ + ": cannot connect (" + (conn() ? trimmed(pq().errorMessage(conn())) : std::string("out of memory")) + ")");
    pq().setClientEncoding(conn(), "UTF8");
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
    const int layout = pq().getisnull(r.get(), 0, 0) ? 0 : std::atoi(pq().getvalue(r.get(), 0, 0));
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
    const std::string sql =
        select(where, with_json, order == Order::file ? "file COLLATE \"C\", file_bytes COLLATE \"C\"" : "ok DESC, analysed_at DESC", limit);
    std::vector<const char*> p;
    for (const auto& s : params) p.push_back(s.c_str());
    if (!pq().sendQueryParams(conn(), sql.c_str(), int(p.size()), nullptr, p.data(), nullptr, nullptr, 0))
      throw std::runtime_error(name_ + ": query failed: " + trimmed(pq().errorMessage(conn())));
    pq().setSingleRowMode(conn());  // a row at a time: an export of a million rows is not held at once
    std::string error;
    for (;;) {
      const Result r(pq().getResult(conn()), pq().clear);
      if (!r) break;
      const ExecStatusType status = pq().resultStatus(r.get());
      if (status == PGRES_SINGLE_TUPLE) {
        std::vector<const char*> c(kColumnCount, nullptr);
        for (int i = 0; i < kColumnCount; ++i)
          if (!pq().getisnull(r.get(), 0, i)) c[std::size_t(i)] = pq().getvalue(r.get(), 0, i);
        if (error.empty()) fn(row_from_text(c));
      } else if (status != PGRES_TUPLES_OK && error.empty()) {
        error = trimmed(pq().resultErrorMessage(r.get()));
      }
    }
    if (!error.empty()) throw std::runtime_error(name_ + ": query failed: " + error);
  }

 private:
  Result exec(const std::string& sql, const std::vector<std::string>& params, const std::vector<bool>* null = nullptr) {
    std::vector<const char*> p;
    for (std::size_t i = 0; i < params.size(); ++i) p.push_back(null && (*null)[i] ? nullptr : params[i].c_str());
    Result r(pq().execParams(conn(), sql.c_str(), int(p.size()), nullptr, p.data(), nullptr, nullptr, 0), pq().clear);
    const ExecStatusType status = r ? pq().resultStatus(r.get()) : PGRES_FATAL_ERROR;
    if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK)
      throw std::runtime_error(name_ + ": " + trimmed(r ? pq().resultErrorMessage(r.get()) : pq().errorMessage(conn())));
    return r;
  }

  std::string name_;
  std::unique_ptr<PGconn, void (*)(PGconn*)> connection_;
  PGconn* conn() const { return connection_.get(); }
};

}  // namespace

std::unique_ptr<Store> open_postgres(const std::string& uri, Access access) { return std::make_unique<PostgresStore>(uri, access); }

}  // namespace reuleaux::store::detail
