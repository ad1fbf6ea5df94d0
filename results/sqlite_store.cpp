// The SQLite connection (libsqlite3): one file, opened with a busy timeout so that a second
// writer waits its turn a while before the write fails to the spool.
#include <sqlite3.h>

#include <filesystem>

#include "results/sql_connection.hpp"

namespace kenka::results {

namespace {

// A statement, run to its first row when made (so that an INSERT runs whether or not its rows
// are read), finalised when it goes.
class SqliteRows final : public SqlRows {
 public:
  SqliteRows(sqlite3* db, const std::string& sql, const std::vector<SqlValue>& values, const std::string& where)
      : db_(db), where_(where) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK) fail("preparing");
    for (std::size_t i = 0; i < values.size(); ++i) {
      const int k = static_cast<int>(i) + 1;
      if (const auto* t = std::get_if<std::string>(&values[i]))
        sqlite3_bind_text(s_, k, t->data(), static_cast<int>(t->size()), SQLITE_TRANSIENT);
      else if (const auto* n = std::get_if<std::int64_t>(&values[i]))
        sqlite3_bind_int64(s_, k, *n);
      else
        sqlite3_bind_double(s_, k, std::get<double>(values[i]));
    }
    row_ = step();
  }
  ~SqliteRows() override { sqlite3_finalize(s_); }
  SqliteRows(const SqliteRows&) = delete;
  SqliteRows& operator=(const SqliteRows&) = delete;

  bool next() override {
    if (first_) {
      first_ = false;
      return row_;
    }
    return row_ && (row_ = step());
  }
  std::string text(int i) const override {
    const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(s_, i));
    return t ? std::string(t, static_cast<std::size_t>(sqlite3_column_bytes(s_, i))) : std::string();
  }
  std::int64_t integer(int i) const override { return sqlite3_column_int64(s_, i); }
  double real(int i) const override { return sqlite3_column_double(s_, i); }

 private:
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("running");
  }
  [[noreturn]] void fail(const char* what) const {
    throw StoreError(where_ + ": " + what + " a statement: " + sqlite3_errmsg(db_));
  }

  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
  std::string where_;
  bool row_ = false, first_ = true;
};

class SqliteConnection final : public SqlConnection {
 public:
  explicit SqliteConnection(const std::string& path) : path_(path), where_("the results store " + path) {
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOFOLLOW,
                        nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw StoreError(where_ + ": cannot be opened (" + why + ")");
    }
    sqlite3_busy_timeout(db_, 2000);  // a writer beside this one: wait for it, 2 s at most
    try {
      exec("PRAGMA foreign_keys = ON");
    } catch (...) {
      // No destructor runs for a constructor that throws.
      sqlite3_close(db_);
      db_ = nullptr;
      throw;
    }
  }
  ~SqliteConnection() override { sqlite3_close(db_); }

  void exec(const std::string& sql) override {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string why = err ? err : sqlite3_errmsg(db_);
      sqlite3_free(err);
      throw StoreError(where_ + ": " + why);
    }
  }
  std::unique_ptr<SqlRows> query(const std::string& sql, const std::vector<SqlValue>& values) override {
    return std::make_unique<SqliteRows>(db_, sql, values, where_);
  }
  void begin() override { exec("BEGIN IMMEDIATE"); }
  void commit() override { exec("COMMIT"); }
  void rollback() noexcept override { sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr); }
  std::string describe() const override { return "sqlite " + path_; }

 private:
  std::string path_, where_;
  sqlite3* db_ = nullptr;
};

}  // namespace

std::unique_ptr<SqlConnection> sqlite_connection(const std::string& path) {
  return std::make_unique<SqliteConnection>(path);
}

std::unique_ptr<ResultStore> open_sqlite_store(const std::string& path) {
  return sql_store(sqlite_connection(path));
}

}  // namespace kenka::results
