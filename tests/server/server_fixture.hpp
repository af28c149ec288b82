#pragma once
// A planning server started in-process on a free loopback port, and a client for it.

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "sbcorla/server/planning_server.hpp"

namespace sbcorla::test {

/// A server serving on its own thread from construction to destruction.
class RunningServer {
 public:
  explicit RunningServer(server::ServerOptions options = {});
  ~RunningServer();
  RunningServer(const RunningServer&) = delete;
  RunningServer& operator=(const RunningServer&) = delete;

  [[nodiscard]] int port() const { return server_->port(); }
  [[nodiscard]] server::PlanningServer& server() { return *server_; }
  /// A client of this server (with the bearer token when `token` is not empty).
  [[nodiscard]] std::unique_ptr<httplib::Client> client(const std::string& token = {}) const;
  /// Stops the server (the destructor then does nothing more).
  void stop();

 private:
  std::unique_ptr<server::PlanningServer> server_;
  std::thread serving_;
};

/// The JSON body of `res` (a failed test when it is not JSON).
nlohmann::json bodyOf(const httplib::Result& res);
/// POSTs JSON.
httplib::Result postJson(httplib::Client& client, const std::string& path, const nlohmann::json& body);
/// The dissertation example's problem as the texts POST /api/problems takes.
nlohmann::json dissertationTexts();
/// Polls GET /api/jobs/ID until the job has ended (or `patience` runs out); returns it.
nlohmann::json waitForJob(httplib::Client& client, const std::string& id,
                          std::chrono::seconds patience = std::chrono::seconds(120));

/// One Server-Sent Event as a stream delivers it.
struct StreamedEvent {
  std::string name;
  nlohmann::json data;
};
/// Reads a stream until it closes, or `enough` returns true for the events so far (then the
/// client hangs up).
std::vector<StreamedEvent> readStream(httplib::Client& client, const std::string& path,
                                      const std::function<bool(const std::vector<StreamedEvent>&)>& enough = {});

}  // namespace sbcorla::test
