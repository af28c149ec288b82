#pragma once
/// @file online_driver.hpp
/// @brief An online session as a front end drives it (docs/online.md): events in as JSON,
/// every plan out as a JSON object through a sink, and after each event that changes the
/// plan an improver thread that runs the session's improvement for a while. The command
/// (`sbcorla online`), the Python module and the planning server share it.

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include <nlohmann/json.hpp>

#include "sbcorla/online/online_session.hpp"

namespace sbcorla::service {

/// @brief A plan as the online protocol writes it: `{"type":"plan","version":...}`, with the
/// solution graph unless `brief`.
nlohmann::ordered_json planJson(const OnlineSession& session, const PlanVersion& version, bool brief);

/// @brief How the driver runs the session.
struct OnlineDriverOptions {
  double improveSeconds = 2;                  ///< improvement after each event that changes the plan (0: repair only)
  bool brief = false;                         ///< plans without their solution graph
  const std::atomic<bool>* cancel = nullptr;  ///< cuts an improvement short (a signal)
};

/// @brief Drives one session. The sink receives every output object, one at a time (calls
/// are serialised), from the caller's thread or the improver's.
class OnlineDriver {
 public:
  using Sink = std::function<void(const nlohmann::ordered_json&)>;

  /// @brief Plans for `problem` at once and sends that plan (then, with a store in `params`,
  /// the plan its evidence gives), and starts improving. With a store, what accommodation
  /// learns is saved to it after each outcomes event and at the end. Throws
  /// std::invalid_argument for bad parameters, std::runtime_error for a store that cannot be
  /// read.
  OnlineDriver(const Problem& problem, OnlineParams params, OnlineDriverOptions options, Sink sink);
  /// @brief Stops the improver (not waiting for its time to run out).
  ~OnlineDriver();
  OnlineDriver(const OnlineDriver&) = delete;
  OnlineDriver& operator=(const OnlineDriver&) = delete;

  /// @brief Applies one event (a JSON text): sends the plan that answers it, or
  /// `{"type":"unchanged"}`; a refused event sends `{"type":"error","line":N,"message":...}`
  /// and is returned as that message (`source:line: why`), the session unchanged.
  std::optional<std::string> submit(std::string_view text, std::size_t line, std::string_view source = "<stdin>");
  /// @brief At the end of the events: lets the last improvement run out its time (or the
  /// cancellation cut it), then saves what was learned to the repository.
  void finish();

  [[nodiscard]] const OnlineSession& session() const { return *session_; }
  /// @brief Events refused so far.
  [[nodiscard]] std::size_t refused() const { return refused_; }

 private:
  void send(const nlohmann::ordered_json& j);
  void startImprover();
  void stopImprover();

  OnlineDriverOptions options_;
  Sink sink_;
  std::mutex sinkMutex_;
  std::shared_ptr<LearnedStore> store_;
  std::unique_ptr<OnlineSession> session_;
  std::atomic<bool> stopImproving_{false};
  std::jthread improver_;
  std::size_t refused_ = 0;
};

}  // namespace sbcorla::service
