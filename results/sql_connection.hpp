// What the results store needs of a SQL database (issue #36), so that one store (sql_store.cpp)
// speaks to SQLite (sqlite_store.cpp) and to PostgreSQL (postgres_store.cpp) alike: statements
// with `?` for each value, rows read by column, and a write transaction that keeps other
// writers out until it ends (SQLite's BEGIN IMMEDIATE; PostgreSQL's transaction-level advisory
// lock, so that two hosts rating the same player one after the other never lose an update).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "results/result_store.hpp"

namespace kenka::results {

using SqlValue = std::variant<std::string, std::int64_t, double>;

// A query's rows, one after another.
class SqlRows {
 public:
  virtual ~SqlRows() = default;
  virtual bool next() = 0;  // true while there is a row
  virtual std::string text(int column) const = 0;
  virtual std::int64_t integer(int column) const = 0;
  virtual double real(int column) const = 0;
};

class SqlConnection {
 public:
  virtual ~SqlConnection() = default;
  // Statements without values (the migrations: several, separated by ';'). Throws StoreError.
  virtual void exec(const std::string& sql) = 0;
  // One statement, its `?` bound in order. Throws StoreError.
  virtual std::unique_ptr<SqlRows> query(const std::string& sql, const std::vector<SqlValue>& values) = 0;
  virtual void begin() = 0;  // a write transaction, other writers kept out
  virtual void commit() = 0;
  virtual void rollback() noexcept = 0;
  virtual std::string describe() const = 0;  // "sqlite PATH", "postgresql HOST:PORT/DB"
};

std::unique_ptr<SqlConnection> sqlite_connection(const std::string& path);
// `url`: postgresql://[user[:password]@]host[:port]/db[?...] (libpq's own URL).
std::unique_ptr<SqlConnection> postgres_connection(const std::string& url);
// The store over a connection: its migrations applied. Throws StoreError.
std::unique_ptr<ResultStore> sql_store(std::unique_ptr<SqlConnection> db);

}  // namespace kenka::results
