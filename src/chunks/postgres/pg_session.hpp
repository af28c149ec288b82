#pragma once
// The PostgreSQL backend's connection: one libpqxx connection, its settings (the schema as
// search_path, the lock timeout), and transactions run through it with the backend's retry
// rules. A caller serialises the calls (PgStore's mutex).
//
// Retries: a transaction is run again as a whole, from the start (everything it wrote was
// rolled back by the server) when
// - the connection was lost (the server restarted, a network error): reconnected with a
//   backoff of 0.1 s doubling to 3.2 s, 8 attempts over about 10 s in all; then a
//   std::runtime_error naming the location and the reason;
// - a deadlock or a serialization failure was detected: up to 10 times.
// A commit whose result is unknown (the connection broke during COMMIT) is not simply run
// again, which would count a batch twice: every write transaction also writes a token of its
// own to `write_tokens`, and after reconnecting the token says whether it committed.
// A lock wait past the lock timeout is StoreLocked; any other error a std::runtime_error
// naming the location (password hidden) with PostgreSQL's reason.

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <pqxx/pqxx>

#include "postgres/pg_location.hpp"
#include "sbcorla/chunks/store_types.hpp"

namespace sbcorla {

class PgSession {
 public:
  /// Connects (once: a server that cannot be reached now is an error now, not retried).
  PgSession(PgLocation where, const StoreOptions& options);
  ~PgSession();
  PgSession(const PgSession&) = delete;
  PgSession& operator=(const PgSession&) = delete;

  /// Runs `work` in one read-write transaction, retried as the file comment says.
  void write(const std::function<void(pqxx::work&)>& work);
  /// Runs `work` in one read-only transaction (repeatable read: one snapshot), retried on a
  /// lost connection.
  void read(const std::function<void(pqxx::transaction_base&)>& work);
  /// Runs `work`, which must be one statement (atomic and consistent by itself), outside a
  /// transaction block: one round trip instead of three. Retried on a lost connection.
  void readOne(const std::function<void(pqxx::transaction_base&)>& work);
  /// Runs `work` outside the retry rules and the write tokens (the schema's creation, which
  /// makes the token table), in a transaction of its own; errors translated all the same.
  void setUp(const std::function<void(pqxx::work&)>& work);
  /// Statements prepared on this and every later connection (name, SQL).
  void prepare(std::vector<std::pair<std::string, std::string>> statements);

  [[nodiscard]] const PgLocation& where() const { return where_; }
  /// `text` with the location's password, if any, replaced by ***.
  [[nodiscard]] std::string scrubbed(std::string text) const;

 private:
  pqxx::connection& connection();
  void connect();
  /// Runs `attempt` until it returns, with the retry rules; sets `*inDoubt` when a commit
  /// broke off (the next attempt checks whether it went through).
  void retried(const std::function<void(pqxx::connection&)>& attempt, bool* inDoubt);
  [[noreturn]] void fail(const std::exception& e) const;

  PgLocation where_;
  double lockTimeoutSeconds_;
  std::vector<std::string> secrets_;
  std::vector<std::pair<std::string, std::string>> statements_;
  std::unique_ptr<pqxx::connection> conn_;
};

/// `values` as the text of a PostgreSQL array literal (for a `$n::text[]` parameter).
std::string pgArray(const std::vector<std::string>& values);
std::string pgArray(const std::vector<std::int64_t>& values);

}  // namespace sbcorla
