#pragma once
/// @file session_board.hpp
/// @brief The server's online sessions (docs/online.md): each a service::OnlineDriver on a
/// problem, its outputs (plans, "unchanged", errors) in an EventLog for the streams, the
/// event lines posted kept beside them. At most `maxSessions` are open at once.

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/server/event_log.hpp"
#include "sbcorla/service/online_driver.hpp"

namespace sbcorla::server {

/// @brief Too many sessions are open (HTTP 503).
class TooManySessions : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// @brief The session was closed (HTTP 409).
class SessionClosed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// @brief What a session is opened with.
struct SessionSpec {
  std::string problemId;
  std::shared_ptr<const Problem> problem;
  nlohmann::json parameters = nlohmann::json::object();  ///< onlineParamTable's keys
  double improveSeconds = 1;
  std::shared_ptr<LearnedStore> store;  ///< opened for writing (null: none)
  std::string repositoryName;
};

class SessionBoard {
 public:
  /// @brief At most `maxSessions` open, each keeping its last `keptOutputs` outputs.
  SessionBoard(std::size_t maxSessions, std::size_t keptOutputs);
  ~SessionBoard();
  SessionBoard(const SessionBoard&) = delete;
  SessionBoard& operator=(const SessionBoard&) = delete;

  /// @brief Opens a session and plans at once; std::invalid_argument for bad parameters,
  /// TooManySessions. Returns its description.
  nlohmann::json open(SessionSpec spec);
  /// @brief Applies each non-blank line of `body` in turn; returns what the session wrote
  /// meanwhile (nullopt: no such session). SessionClosed for a closed session.
  std::optional<nlohmann::json> post(const std::string& id, const std::string& body);
  /// @brief The session's events and outputs (nullopt: no such session).
  [[nodiscard]] std::optional<nlohmann::json> describe(const std::string& id) const;
  /// @brief One line per open session.
  [[nodiscard]] std::vector<nlohmann::json> list() const;
  [[nodiscard]] std::shared_ptr<const EventLog> outputs(const std::string& id) const;
  /// @brief Ends a session (its last improvement cut short, its learning saved) and forgets
  /// it; returns its last description (nullopt: no such session).
  std::optional<nlohmann::json> close(const std::string& id);
  /// @brief Ends every session.
  void closeAll();
  [[nodiscard]] std::size_t count() const;

 private:
  struct Session;
  [[nodiscard]] std::shared_ptr<Session> find(const std::string& id) const;
  static nlohmann::json describeSession(const Session& s, bool full);

  std::size_t maxSessions_;
  std::size_t keptOutputs_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Session>> sessions_;
  std::uint64_t next_ = 1;
};

}  // namespace sbcorla::server
