#pragma once
// The tests' PostgreSQL server (pg_server.sh) and fresh repositories in it, one schema each.
// The server is the one the ctest fixture `pg_server` started (its state directory in
// SBCORLA_TEST_PG_STATE), or one named by SBCORLA_TEST_POSTGRES (a location), or, for a test
// binary run by itself, one it starts on first use and stops at exit. Without a server
// binary there is none: the tests skip, printing why.

#include <optional>
#include <string>

namespace sbcorla::test {

/// The server's location (superuser `sbcorla`, no password, database `postgres`); nullopt
/// with the reason in `why` when there is no server.
std::optional<std::string> pgTestServer(std::string* why = nullptr);

/// `pgTestServer()` with `?schema=NAME`: a repository of its own in the server's database.
std::string pgSchemaLocation(const std::string& base, const std::string& schema);

/// A schema name no other test (of this process or another) uses.
std::string uniquePgSchema(const std::string& prefix);

/// Runs one SQL command on the server (as its superuser); throws std::runtime_error.
void pgExec(const std::string& base, const std::string& sql);
/// The first column of the first row of a query, as text ("" for none or NULL).
std::string pgQuery(const std::string& base, const std::string& sql);

/// A PostgreSQL server of one test's own (pg_server.sh in a temporary state directory),
/// for a test that stops or restarts it; stopped and removed by the destructor.
class PgServerProcess {
 public:
  PgServerProcess();
  ~PgServerProcess();
  PgServerProcess(const PgServerProcess&) = delete;
  PgServerProcess& operator=(const PgServerProcess&) = delete;
  /// Its location; nullopt, with the reason in why(), when none could start.
  [[nodiscard]] const std::optional<std::string>& location() const { return location_; }
  [[nodiscard]] const std::string& why() const { return why_; }
  /// pg_ctl restart (stop -m fast, start on the same port); whether it worked.
  bool restart();

 private:
  std::string state_;
  std::optional<std::string> location_;
  std::string why_;
};

/// Registers the scratch maker of the `postgresql` backend (store_locations.hpp).
void registerPgScratchMaker();

}  // namespace sbcorla::test
