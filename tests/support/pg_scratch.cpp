#include "support/pg_scratch.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>
#include <pqxx/pqxx>

#include "support/store_locations.hpp"

namespace sbcorla::test {

namespace {

const std::filesystem::path kScript = std::filesystem::path(SBCORLA_SOURCE_DIR) / "tests/support/pg_server.sh";

std::string firstLine(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

struct Server {
  std::optional<std::string> location;
  std::string why;
  std::filesystem::path state;  // empty: not ours to restart
  bool own = false;             // started by this process: stopped at exit
};

/// Reads what pg_server.sh start left in `state`.
void readState(Server& s, const std::filesystem::path& state) {
  if (std::filesystem::exists(state / "skip")) {
    s.why = firstLine(state / "skip");
  } else if (std::filesystem::exists(state / "location")) {
    s.location = firstLine(state / "location");
    s.state = state;
  } else {
    s.why = "the PostgreSQL server of the tests did not start (no " + (state / "location").string() + ")";
  }
}

void stopOwnServer();

Server& server() {
  static Server s = [] {
    Server found;
    if (const char* location = std::getenv("SBCORLA_TEST_POSTGRES"); location && *location) {
      found.location = location;
    } else if (const char* fixture = std::getenv("SBCORLA_TEST_PG_STATE"); fixture && *fixture) {
      readState(found, fixture);
    } else {  // run by itself: a server of its own for this process
      const std::filesystem::path state =
          std::filesystem::temp_directory_path() / fmt::format("sbcorla-pg-state-{}", ::getpid());
      const std::string command = fmt::format("bash '{}' start '{}' >/dev/null", kScript.string(), state.string());
      if (std::system(command.c_str()) != 0) {
        found.why = "tests/support/pg_server.sh could not start a PostgreSQL server";
      } else {
        readState(found, state);
        found.own = true;
        found.state = state;
        std::atexit(stopOwnServer);
      }
    }
    return found;
  }();
  return s;
}

void stopOwnServer() {
  const Server& s = server();
  if (!s.own) return;
  const std::string command = fmt::format("bash '{}' stop '{}' >/dev/null 2>&1", kScript.string(), s.state.string());
  if (std::system(command.c_str()) != 0) std::fputs("pg_server.sh stop failed\n", stderr);
}

}  // namespace

std::optional<std::string> pgTestServer(std::string* why) {
  static std::mutex m;
  const std::lock_guard lock(m);
  const Server& s = server();
  if (!s.location && why) *why = s.why;
  return s.location;
}

std::string pgSchemaLocation(const std::string& base, const std::string& schema) {
  return base + (base.find('?') == std::string::npos ? "?" : "&") + "schema=" + schema;
}

std::string uniquePgSchema(const std::string& prefix) {
  static std::atomic<int> n{0};
  return fmt::format("{}_{}_{}", prefix, ::getpid(), n.fetch_add(1));
}

void pgExec(const std::string& base, const std::string& sql) {
  pqxx::connection c(base);
  pqxx::nontransaction t(c);
  t.exec(sql);
}

std::string pgQuery(const std::string& base, const std::string& sql) {
  pqxx::connection c(base);
  pqxx::nontransaction t(c);
  const pqxx::result r = t.exec(sql);
  return r.empty() || r[0][0].is_null() ? std::string() : r[0][0].as<std::string>();
}

PgServerProcess::PgServerProcess() {
  static std::atomic<int> n{0};
  state_ = (std::filesystem::temp_directory_path() / fmt::format("sbcorla-pg-own-{}-{}", ::getpid(), n++)).string();
  const std::string command = fmt::format("bash '{}' start '{}' >/dev/null", kScript.string(), state_);
  if (std::system(command.c_str()) != 0) {
    why_ = "tests/support/pg_server.sh could not start a PostgreSQL server";
    return;
  }
  Server s;
  readState(s, state_);
  location_ = s.location;
  why_ = s.why;
}

PgServerProcess::~PgServerProcess() {
  const std::string command = fmt::format("bash '{}' stop '{}' >/dev/null 2>&1", kScript.string(), state_);
  if (std::system(command.c_str()) != 0) std::fputs("pg_server.sh stop failed\n", stderr);
}

bool PgServerProcess::restart() {
  if (!location_) return false;
  const std::string command = fmt::format("bash '{}' restart '{}'", kScript.string(), state_);
  return std::system(command.c_str()) == 0;
}

void registerPgScratchMaker() {
  ScratchMaker maker;
  maker.make = [](std::size_t) -> std::optional<std::pair<std::string, std::function<void()>>> {
    std::string why;
    const auto base = pgTestServer(&why);
    if (!base) return std::nullopt;
    const std::string schema = uniquePgSchema("scratch");
    return std::pair(pgSchemaLocation(*base, schema), [base = *base, schema] {
      try {
        pgExec(base, "DROP SCHEMA IF EXISTS " + schema + " CASCADE");
      } catch (const std::exception& e) {  // the server gone: its directory goes with it
        std::fprintf(stderr, "dropping schema %s: %s\n", schema.c_str(), e.what());
      }
    });
  };
  std::string why;
  if (!pgTestServer(&why)) maker.why = "no PostgreSQL server for the tests: " + why;
  registerScratchMaker("postgresql", std::move(maker));
}

}  // namespace sbcorla::test
