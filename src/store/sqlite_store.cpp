// The SQLite backend: one file, WAL journal, many processes of one machine writing at once.
//
// Why it holds under concurrency (sqlite.org/wal.html, /lang_transaction.html): in WAL mode
// readers never block the writer; writers take turns on one lock, and each put is a single
// INSERT … ON CONFLICT in its own transaction, which asks for the write lock at once, so the busy
// handler (a minute) waits for it instead of failing. A commit in WAL mode with synchronous=NORMAL
// survives the process being killed (only a power loss can take the last commits back). WAL needs
// shared memory, so the file must be on a local disk: on a cluster each shard writes its own
// store and `reuleaux merge` joins them, or all write one PostgreSQL database.
#include "backend.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <thread>

namespace reuleaux::store::detail {
namespace {

class SqliteStore final : public Store {
 public:
  SqliteStore(const std::string& path, Access access) : path_(path) {
    const int flags = access == Access::write ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READONLY;
    sqlite3* opened = nullptr;
    const int rc = sqlite3_open_v2(path.c_str(), &opened, flags | SQLITE_OPEN_NOMUTEX, nullptr);
    connection_.reset(opened);  // closed by the holder, also when a step below throws
    if (rc != SQLITE_OK) throw std::runtime_error(path + ": cannot open the store (" + (opened ? sqlite3_errmsg(opened) : "out of memory") + ")");
    sqlite3_busy_timeout(db(), 60000);
    sqlite3_extended_result_codes(db(), 1);
    if (access == Access::write) {
      // Switching a new file to WAL needs it alone for a moment, and SQLite answers that request
      // busy at once, without its busy handler, while another process is creating the same
      // store: that one step is retried for as long as the handler would wait.
      for (int waited_ms = 0;; waited_ms += 20) {
        if (sqlite3_exec(db(), "PRAGMA journal_mode=WAL", nullptr, nullptr, nullptr) == SQLITE_OK) break;
        if ((sqlite3_errcode(db()) != SQLITE_BUSY && sqlite3_errcode(db()) != SQLITE_LOCKED) || waited_ms >= 60000) exec("PRAGMA journal_mode=WAL");
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      exec("PRAGMA synchronous=NORMAL");
      exec("BEGIN IMMEDIATE");
      exec(kCreate);
      exec("INSERT INTO reuleaux_store (layout) SELECT " + std::to_string(kLayout) + " WHERE NOT EXISTS (SELECT 1 FROM reuleaux_store)");
      exec("COMMIT");
    } else {
      exec("PRAGMA query_only=1");
    }
    check_layout();
  }

  void put(const Row& row) override {
    Statement s(*this, kUpsert);
    bind(s, values(row));
    s.step_all();
  }

  std::string name() const override { return path_; }

 protected:
  void rows(const std::string& where, const std::vector<std::string>& params, bool with_json, Order order, std::size_t limit,
            const std::function<void(Row&&)>& fn) override {
    // SQLite compares text as bytes, which is the order wanted.
    Statement s(*this, select(where, with_json, order == Order::file ? "file, file_bytes" : "ok DESC, analysed_at DESC", limit));
    std::vector<Value> v(params.begin(), params.end());
    bind(s, v);
    while (s.step()) fn(s.row());
  }

 private:
  /// A prepared statement; refuses text after the first statement (a --where cannot smuggle one).
  struct Statement {
    Statement(SqliteStore& store, const std::string& sql) : store_(store) {
      const char* tail = nullptr;
      if (sqlite3_prepare_v2(store.db(), sql.c_str(), int(sql.size()), &stmt, &tail) != SQLITE_OK) store.fail("cannot run the query");
      if (tail && std::string(tail).find_first_not_of(" \t\r\n;") != std::string::npos) {
        sqlite3_finalize(stmt);
        throw std::runtime_error(store.path_ + ": one condition only, no second statement");
      }
    }
    ~Statement() { sqlite3_finalize(stmt); }
    bool step() {
      const int rc = sqlite3_step(stmt);
      if (rc == SQLITE_ROW) return true;
      if (rc != SQLITE_DONE) store_.fail("query failed");
      return false;
    }
    void step_all() {
      while (step()) {
      }
    }
    Row row() {
      std::vector<std::string> text(kColumnCount);
      std::vector<const char*> c(kColumnCount, nullptr);
      for (int i = 0; i < kColumnCount; ++i) {
        const int type = sqlite3_column_type(stmt, i);
        if (type == SQLITE_NULL) continue;
        if (type == SQLITE_FLOAT) {  // all 17 digits: column_text would give 15
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.17g", sqlite3_column_double(stmt, i));
          text[std::size_t(i)] = buf;
        } else {
          const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt, i));
          text[std::size_t(i)].assign(p, std::size_t(sqlite3_column_bytes(stmt, i)));
        }
        c[std::size_t(i)] = text[std::size_t(i)].c_str();
      }
      return row_from_text(c);
    }
    SqliteStore& store_;
    sqlite3_stmt* stmt = nullptr;
  };

  void bind(Statement& s, const std::vector<Value>& v) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      const int k = int(i) + 1;
      int rc = SQLITE_OK;
      if (const auto* x = std::get_if<std::int64_t>(&v[i]))
        rc = sqlite3_bind_int64(s.stmt, k, *x);
      else if (const auto* d = std::get_if<double>(&v[i]))
        rc = sqlite3_bind_double(s.stmt, k, *d);
      else if (const auto* t = std::get_if<std::string>(&v[i]))
        rc = sqlite3_bind_text(s.stmt, k, t->data(), int(t->size()), SQLITE_TRANSIENT);
      else
        rc = sqlite3_bind_null(s.stmt, k);
      if (rc != SQLITE_OK) fail("cannot bind a value");
    }
  }

  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db(), sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string why = err ? err : sqlite3_errmsg(db());
      sqlite3_free(err);
      throw std::runtime_error(path_ + ": " + why);
    }
  }

  void check_layout() {
    Statement s(*this, "SELECT max(layout) FROM reuleaux_store");
    const int layout = s.step() ? sqlite3_column_int(s.stmt, 0) : 0;
    if (layout != kLayout)
      throw std::runtime_error(path_ + ": a store of layout " + std::to_string(layout) + ", this program reads layout " + std::to_string(kLayout));
  }

  [[noreturn]] void fail(const std::string& what) {
    std::string why = sqlite3_errmsg(db());
    if (sqlite3_errcode(db()) == SQLITE_BUSY) why += " (another process held the store for over a minute)";
    throw std::runtime_error(path_ + ": " + what + ": " + why);
  }

  std::string path_;
  std::unique_ptr<sqlite3, int (*)(sqlite3*)> connection_{nullptr, sqlite3_close};
  sqlite3* db() const { return connection_.get(); }
};

}  // namespace

std::unique_ptr<Store> open_sqlite(const std::string& path, Access access) { return std::make_unique<SqliteStore>(path, access); }

}  // namespace reuleaux::store::detail
