#pragma once
/// @file event_log.hpp
/// @brief What a job or a session has said, in order, for any number of readers that each
/// follow it at their own pace (the server's event streams): appended by one side, read by
/// index with a wait, closed when nothing more will come. It holds at most `capacity`
/// events; beyond that the oldest go and a late reader starts at the oldest kept.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

namespace sbcorla::server {

/// @brief One event: its name (`progress`, `plan`, ...) and its data (a JSON text).
struct LoggedEvent {
  std::string name;
  std::string data;
};

class EventLog {
 public:
  explicit EventLog(std::size_t capacity = 4096);

  /// @brief Adds an event and wakes the readers; ignored once closed.
  void append(std::string name, std::string data);
  /// @brief No more events: readers get what is left, then the end.
  void close();
  /// @brief Wakes every reader at once (the server is stopping).
  void wake();

  /// @brief What a reader gets: the events from its index on, the index after them, and
  /// whether the log has closed (and the reader has everything).
  struct Slice {
    std::vector<LoggedEvent> events;
    std::size_t next = 0;
    bool ended = false;
  };
  /// @brief The events from index `from` on; waits up to `wait` while there are none and the
  /// log is open, or until `stop()` returns true (checked at every wake).
  template <class Stop>
  Slice readFrom(std::size_t from, std::chrono::milliseconds wait, Stop stop) const {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, wait, [&] { return closed_ || from < total_ || stop(); });
    return sliceLocked(from);
  }
  /// @brief How many events were ever appended.
  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] bool closed() const;
  /// @brief Every event kept, oldest first.
  [[nodiscard]] std::vector<LoggedEvent> kept() const;

 private:
  [[nodiscard]] Slice sliceLocked(std::size_t from) const;

  std::size_t capacity_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::deque<LoggedEvent> events_;
  std::size_t total_ = 0;  // appended ever; events_ holds the last events_.size() of them
  bool closed_ = false;
};

}  // namespace sbcorla::server
