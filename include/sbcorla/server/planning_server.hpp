#pragma once
/// @file planning_server.hpp
/// @brief `sbcorla serve`: the planning server (docs/server.md, docs/openapi.yaml). Problems,
/// solve jobs with their progress as Server-Sent Events, online sessions, the repositories it
/// was started with, the validator, and the web page, over HTTP/JSON on cpp-httplib.
/// Safe by default: loopback unless told otherwise, a bearer token required on any other
/// address, bodies over a size refused, every error a JSON object with a 4xx status.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace sbcorla::server {

/// @brief A repository the server offers, by name.
struct NamedRepository {
  std::string name;
  std::string location;  ///< a learned store's location (store_factory.hpp)
};

/// @brief How the server runs; validate() checks it once.
struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                       ///< 0: any free port (port() tells which)
  std::string token;                     ///< bearer token ("": none; required off loopback)
  std::size_t maxJobs = 2;               ///< solve jobs that run at once
  std::size_t maxQueued = 256;           ///< jobs that wait; beyond, 503
  std::size_t keepJobs = 100;            ///< ended jobs kept for their results
  std::size_t keepProblems = 256;        ///< problems kept
  std::size_t maxSessions = 16;          ///< online sessions open at once
  std::size_t maxStreams = 64;           ///< event streams open at once; beyond, 503
  std::size_t maxBodyBytes = 16u << 20;  ///< larger bodies get 413
  double defaultTimeLimit = 10;          ///< a job's limit when the request gives none
  double maxTimeLimit = 600;             ///< the largest limit a request may set
  double readTimeoutSeconds = 10;        ///< a client that sends nothing for this long is dropped
  std::size_t threads = 96;              ///< connections served at once
  std::vector<NamedRepository> repositories;
  std::filesystem::path resultsDir;  ///< each ended job's solution as ID.json ("": kept in memory only)
  std::filesystem::path webRoot;     ///< index.html and assets/ ("": no page)
  /// @brief Throws std::invalid_argument naming the option: another address than loopback
  /// without a token, a limit out of range, two repositories of one name, a results
  /// directory that is not a writable directory.
  void validate() const;
};

/// @brief Whether `host` is a loopback address (127.0.0.0/8, ::1, localhost).
bool isLoopback(const std::string& host);
/// @brief Compares two strings in time that depends on their lengths only.
bool constantTimeEqual(const std::string& a, const std::string& b);

/// @brief One route the server registers: its method and its path as docs/openapi.yaml
/// writes it (`/api/jobs/{id}`).
struct Route {
  std::string method;
  std::string path;
};

struct ServerState;

class PlanningServer {
 public:
  /// @brief Validates `options` and registers every route; nothing listens yet.
  explicit PlanningServer(ServerOptions options);
  /// @brief stop(), then waits for the jobs.
  ~PlanningServer();
  PlanningServer(const PlanningServer&) = delete;
  PlanningServer& operator=(const PlanningServer&) = delete;

  /// @brief Binds the address; returns the port (std::runtime_error when it cannot bind).
  int bind();
  /// @brief Serves until stop(); call bind() first.
  void serve();
  /// @brief Cancels every job (each ends with its best and writes it), closes the sessions
  /// and the streams, waits for the running jobs, and ends serve(). Safe from any thread.
  void stop();

  [[nodiscard]] int port() const;
  [[nodiscard]] const std::vector<Route>& routes() const;
  [[nodiscard]] const ServerOptions& options() const;

 private:
  std::unique_ptr<ServerState> state_;
};

}  // namespace sbcorla::server
