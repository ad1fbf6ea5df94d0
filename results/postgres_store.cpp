// The PostgreSQL connection (libpq, issue #36): one store that many hosts share. Values travel
// as text with their types named (text, int8, float8); a double goes as its 17 significant
// digits and comes back as PostgreSQL prints it (shortest exact, since PostgreSQL 12), so a
// rating read is the rating written. Every write transaction first takes one advisory lock
// (kenka's), so that two hosts writing at once take their turns: a player's rating is read and
// rewritten by one of them at a time.
#include <libpq-fe.h>

#include <cstdio>
#include <cstdlib>

#include "results/sql_connection.hpp"

namespace kenka::results {

namespace {

constexpr unsigned kTextOid = 25, kInt8Oid = 20, kFloat8Oid = 701;  // PostgreSQL's pg_type.h
constexpr long long kLockKey = 0x6b656e6b61;                        // "kenka"

// "postgresql://user:secret@db:5432/kenka" without its password, for messages and logs.
std::string without_password(const std::string& url) {
  const auto scheme = url.find("://");
  const auto at = url.find('@');
  if (scheme == std::string::npos || at == std::string::npos || at < scheme) return url;
  const auto colon = url.find(':', scheme + 3);
  if (colon == std::string::npos || colon > at) return url;
  return url.substr(0, colon) + ":***" + url.substr(at);
}

class PgRows final : public SqlRows {
 public:
  explicit PgRows(PGresult* r) : r_(r), n_(PQntuples(r)) {}
  ~PgRows() override { PQclear(r_); }
  PgRows(const PgRows&) = delete;
  PgRows& operator=(const PgRows&) = delete;
  bool next() override { return ++row_ < n_; }
  std::string text(int c) const override {
    return std::string(PQgetvalue(r_, row_, c), static_cast<std::size_t>(PQgetlength(r_, row_, c)));
  }
  std::int64_t integer(int c) const override { return std::strtoll(PQgetvalue(r_, row_, c), nullptr, 10); }
  double real(int c) const override { return std::strtod(PQgetvalue(r_, row_, c), nullptr); }

 private:
  PGresult* r_;
  int n_, row_ = -1;
};

class PgConnection final : public SqlConnection {
 public:
  explicit PgConnection(const std::string& url) : url_(without_password(url)), where_("the results store " + url_) {
    // A database that is down must not hold a host's match: 3 s to connect at most (unless the
    // URL says otherwise: its own keys come after these and win).
    const char* keys[] = {"connect_timeout", "application_name", "dbname", nullptr};
    const char* values[] = {"3", "kenka", url.c_str(), nullptr};
    conn_ = PQconnectdbParams(keys, values, 1);
    if (!conn_ || PQstatus(conn_) != CONNECTION_OK) {
      const std::string why = conn_ ? PQerrorMessage(conn_) : "out of memory";
      PQfinish(conn_);
      conn_ = nullptr;
      throw StoreError(where_ + ": cannot connect (" + trimmed(why) + ")");
    }
    describe_ = std::string("postgresql ") + PQhost(conn_) + ":" + PQport(conn_) + "/" + PQdb(conn_);
    try {
      // A store locked by another writer, or a query that hangs: 5 s, then the spool keeps it.
      exec("SET statement_timeout = 5000; SET client_min_messages = warning");
    } catch (...) {
      PQfinish(conn_);
      conn_ = nullptr;
      throw;
    }
  }
  ~PgConnection() override { PQfinish(conn_); }

  void exec(const std::string& sql) override { check(PQexec(conn_, sql.c_str())); }

  std::unique_ptr<SqlRows> query(const std::string& sql, const std::vector<SqlValue>& values) override {
    // `?` becomes $1, $2, ... (kenka's statements have no `?` in a literal).
    std::string pg;
    int n = 0;
    for (char ch : sql) {
      if (ch == '?')
        pg += "$" + std::to_string(++n);
      else
        pg += ch;
    }
    if (n != static_cast<int>(values.size()))
      throw StoreError(where_ + ": a statement has " + std::to_string(n) + " values, given " +
                       std::to_string(values.size()));
    std::vector<std::string> text(values.size());
    std::vector<const char*> ptrs(values.size());
    std::vector<unsigned> types(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (const auto* t = std::get_if<std::string>(&values[i])) {
        text[i] = *t;
        types[i] = kTextOid;
      } else if (const auto* k = std::get_if<std::int64_t>(&values[i])) {
        text[i] = std::to_string(*k);
        types[i] = kInt8Oid;
      } else {
        char b[40];
        std::snprintf(b, sizeof b, "%.17g", std::get<double>(values[i]));
        text[i] = b;
        types[i] = kFloat8Oid;
      }
      ptrs[i] = text[i].c_str();
    }
    PGresult* r = PQexecParams(conn_, pg.c_str(), n, types.data(), ptrs.data(), nullptr, nullptr, 0);
    check(r, false);
    return std::make_unique<PgRows>(r);
  }

  void begin() override {
    exec("BEGIN");
    try {
      exec("SELECT pg_advisory_xact_lock(" + std::to_string(kLockKey) + ")");
    } catch (...) {
      rollback();
      throw;
    }
  }
  void commit() override { exec("COMMIT"); }
  void rollback() noexcept override {
    if (PGresult* r = PQexec(conn_, "ROLLBACK")) PQclear(r);
  }
  std::string describe() const override { return describe_; }

 private:
  static std::string trimmed(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    for (char& c : s)
      if (c == '\n' || c == '\t') c = ' ';
    return s;
  }
  // Throws StoreError unless `r` succeeded; clears it unless it is kept for its rows.
  void check(PGresult* r, bool clear = true) {
    const ExecStatusType st = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
    if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) {
      const std::string why = r ? PQresultErrorMessage(r) : PQerrorMessage(conn_);
      PQclear(r);
      throw StoreError(where_ + ": " + trimmed(why.empty() ? PQerrorMessage(conn_) : why));
    }
    if (clear) PQclear(r);
  }

  std::string url_, where_, describe_;
  PGconn* conn_ = nullptr;
};

}  // namespace

std::unique_ptr<SqlConnection> postgres_connection(const std::string& url) {
  return std::make_unique<PgConnection>(url);
}

}  // namespace kenka::results
