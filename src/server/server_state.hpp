#pragma once
// What the routes of the planning server share: its options, the problems, jobs and sessions,
// the HTTP server they are registered on, and the count of open event streams.

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <httplib.h>

#include "sbcorla/server/event_log.hpp"
#include "sbcorla/server/job_board.hpp"
#include "sbcorla/server/planning_server.hpp"
#include "sbcorla/server/problem_store.hpp"
#include "sbcorla/server/session_board.hpp"

namespace sbcorla::server {

struct ServerState {
  explicit ServerState(ServerOptions o);

  using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;
  /// Registers a handler for `method` on `path` (docs/openapi.yaml's form, `{name}` for a
  /// path parameter, matched as one segment); errors thrown become JSON replies.
  void add(const std::string& method, const std::string& path, Handler handler);
  /// The repository named `name` (404 naming `field` when the server has none of that name).
  [[nodiscard]] const NamedRepository& repository(const std::string& name, const std::string& field) const;
  /// Replies with `log` as Server-Sent Events from its first event, until it closes or the
  /// server stops (503 when too many streams are open).
  void stream(httplib::Response& res, const std::shared_ptr<const EventLog>& log);

  ServerOptions options;
  httplib::Server http;
  ProblemStore problems;
  JobBoard jobs;
  SessionBoard sessions;
  std::vector<Route> routes;
  std::atomic<std::size_t> streams{0};
  std::atomic<bool> stopping{false};
  int port = -1;
};

void addPageRoutes(ServerState& s);
void addProblemRoutes(ServerState& s);
void addJobRoutes(ServerState& s);
void addSessionRoutes(ServerState& s);
void addRepositoryRoutes(ServerState& s);

}  // namespace sbcorla::server
