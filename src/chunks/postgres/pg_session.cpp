#include "postgres/pg_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "sbcorla/chunks/learned_store.hpp"

namespace sbcorla {

namespace {

/// What an error from libpqxx calls for.
enum class Failure { Lost, InDoubt, Conflict, Locked, Other };

Failure failureOf(const pqxx::failure& e) {
  if (dynamic_cast<const pqxx::in_doubt_error*>(&e) != nullptr) return Failure::InDoubt;
  // The server went away in the middle of a statement: it was not committed.
  if (dynamic_cast<const pqxx::broken_connection*>(&e) != nullptr ||
      dynamic_cast<const pqxx::statement_completion_unknown*>(&e) != nullptr)
    return Failure::Lost;
  if (dynamic_cast<const pqxx::transaction_rollback*>(&e) != nullptr) return Failure::Conflict;
  if (const auto* sql = dynamic_cast<const pqxx::sql_error*>(&e)) {
    const std::string& state = sql->sqlstate();
    // Connection exceptions (08...), the server shutting down, crashed, or still starting.
    if (state.rfind("08", 0) == 0 || state == "57P01" || state == "57P02" || state == "57P03") return Failure::Lost;
    if (state == "40001" || state == "40P01") return Failure::Conflict;
    if (state == "55P03") return Failure::Locked;  // lock_not_available: lock_timeout expired
  }
  return Failure::Other;
}

/// libpq's message on one line.
std::string oneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\t' || c == '\r') c = ' ';
  std::string out;
  for (const char c : text)
    if (c != ' ' || (!out.empty() && out.back() != ' ')) out += c;
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

std::string percentDecoded(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%' && i + 2 < text.size() + 0 && std::isxdigit(static_cast<unsigned char>(text[i + 1])) != 0 &&
        std::isxdigit(static_cast<unsigned char>(text[i + 2])) != 0) {
      out += static_cast<char>(std::stoi(text.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += text[i];
    }
  }
  return out;
}

/// The passwords a location holds (as written and percent-decoded), to keep out of messages.
std::vector<std::string> secretsOf(const std::string& location) {
  std::vector<std::string> out;
  const std::size_t from = location.find("://");
  if (from != std::string::npos) {
    const std::size_t start = from + 3;
    const std::size_t end = std::min(location.find_first_of("/?#", start), location.size());
    const std::size_t at = location.rfind('@', end == 0 ? 0 : end - 1);
    if (at != std::string::npos && at >= start) {
      const std::size_t colon = location.find(':', start);
      if (colon != std::string::npos && colon < at) out.push_back(location.substr(colon + 1, at - colon - 1));
    }
  }
  for (std::size_t at = location.find("password="); at != std::string::npos; at = location.find("password=", at + 1)) {
    const std::size_t value = at + 9;
    out.push_back(location.substr(value, std::min(location.find_first_of("& ;", value), location.size()) - value));
  }
  const std::size_t n = out.size();
  for (std::size_t i = 0; i < n; ++i) out.push_back(percentDecoded(out[i]));
  out.erase(std::remove_if(out.begin(), out.end(), [](const std::string& s) { return s.empty(); }), out.end());
  return out;
}

std::string newToken() {
  static thread_local std::mt19937_64 random{std::random_device{}()};
  return fmt::format("{:016x}{:016x}", random(), random());
}

constexpr int kReconnects = 8;  // 0.1 + 0.2 + ... + 3.2 + 3.2 s: about 10 s
constexpr int kConflicts = 10;

}  // namespace

PgSession::PgSession(PgLocation where, const StoreOptions& options)
    : where_(std::move(where)),
      lockTimeoutSeconds_(options.lockTimeoutSeconds),
      secrets_(secretsOf(where_.connection)) {
  try {
    connect();
  } catch (const pqxx::broken_connection& e) {
    throw std::runtime_error(where_.redacted +
                             ": cannot connect to the PostgreSQL server: " + scrubbed(oneLine(e.what())));
  } catch (const pqxx::failure& e) {
    fail(e);
  }
}

PgSession::~PgSession() = default;

std::string PgSession::scrubbed(std::string text) const {
  for (const std::string& secret : secrets_)
    for (std::size_t at = text.find(secret); at != std::string::npos; at = text.find(secret, at + 3))
      text.replace(at, secret.size(), "***");
  return text;
}

void PgSession::connect() {
  conn_.reset();
  auto conn = std::make_unique<pqxx::connection>(where_.connection);
  // PostgreSQL's lock_timeout 0 waits for ever; the store's 0 does not wait.
  const auto ms = static_cast<long long>(std::max(1.0, std::min(std::round(lockTimeoutSeconds_ * 1000), 2147483647.0)));
  {
    pqxx::nontransaction n(*conn);
    n.exec(fmt::format("SET search_path TO {}; SET lock_timeout = {}", quotedIdentifier(where_.schema), ms));
  }
  for (const auto& [name, sql] : statements_) conn->prepare(name, sql);
  conn_ = std::move(conn);
}

pqxx::connection& PgSession::connection() {
  if (!conn_ || !conn_->is_open()) connect();
  return *conn_;
}

void PgSession::prepare(std::vector<std::pair<std::string, std::string>> statements) {
  for (auto& s : statements) {
    if (conn_) conn_->prepare(s.first, s.second);
    statements_.push_back(std::move(s));
  }
}

void PgSession::fail(const std::exception& e) const {
  const auto* f = dynamic_cast<const pqxx::failure*>(&e);
  if (f != nullptr && failureOf(*f) == Failure::Locked) throw StoreLocked(where_.redacted, lockTimeoutSeconds_);
  throw std::runtime_error(where_.redacted + ": " + scrubbed(oneLine(e.what())));
}

void PgSession::retried(const std::function<void(pqxx::connection&)>& attempt, bool* inDoubt) {
  int reconnects = 0, conflicts = 0;
  double delay = 0.1, waited = 0;
  for (;;) {
    try {
      attempt(connection());
      return;
    } catch (const pqxx::failure& e) {
      const Failure kind = failureOf(e);
      if (kind == Failure::Lost || kind == Failure::InDoubt) {
        if (kind == Failure::InDoubt && inDoubt != nullptr) *inDoubt = true;
        conn_.reset();
        std::string reason = oneLine(e.what());
        while (!conn_) {
          if (reconnects++ == kReconnects)
            throw std::runtime_error(fmt::format(
                "{}: the connection to the PostgreSQL server was lost and could not be made again ({} attempts over "
                "{:.1f} s): {}",
                where_.redacted, kReconnects, waited, scrubbed(reason)));
          std::this_thread::sleep_for(std::chrono::duration<double>(delay));
          waited += delay;
          delay = std::min(delay * 2, 3.2);
          try {
            connect();
          } catch (const pqxx::failure& again) {
            reason = oneLine(again.what());
          }
        }
        continue;
      }
      if (kind == Failure::Conflict && ++conflicts <= kConflicts) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5 * conflicts));
        continue;
      }
      fail(e);
    }
  }
}

void PgSession::write(const std::function<void(pqxx::work&)>& work) {
  const std::string token = newToken();
  bool inDoubt = false;
  retried(
      [&](pqxx::connection& conn) {
        if (inDoubt) {  // the last attempt's commit broke off: did it go through?
          pqxx::read_transaction check(conn);
          if (!check.exec_params("SELECT 1 FROM write_tokens WHERE token = $1", token).empty()) return;
          inDoubt = false;
        }
        pqxx::work w(conn);
        w.exec_params("INSERT INTO write_tokens (token) VALUES ($1)", token);
        work(w);
        w.commit();
      },
      &inDoubt);
}

void PgSession::read(const std::function<void(pqxx::transaction_base&)>& work) {
  retried(
      [&](pqxx::connection& conn) {
        pqxx::transaction<pqxx::repeatable_read, pqxx::read_only> r(conn);
        work(r);
        r.commit();
      },
      nullptr);
}

void PgSession::readOne(const std::function<void(pqxx::transaction_base&)>& work) {
  retried(
      [&](pqxx::connection& conn) {
        pqxx::nontransaction n(conn);
        work(n);
      },
      nullptr);
}

void PgSession::setUp(const std::function<void(pqxx::work&)>& work) {
  try {
    pqxx::work w(connection());
    work(w);
    w.commit();
  } catch (const pqxx::failure& e) {
    fail(e);
  }
}

std::string pgArray(const std::vector<std::string>& values) {
  std::string out = "{";
  for (const std::string& v : values) {
    if (out.size() > 1) out += ',';
    out += '"';
    for (const char c : v) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    out += '"';
  }
  return out + "}";
}

std::string pgArray(const std::vector<std::int64_t>& values) {
  std::string out = "{";
  for (const std::int64_t v : values) out += (out.size() > 1 ? "," : "") + std::to_string(v);
  return out + "}";
}

}  // namespace sbcorla
