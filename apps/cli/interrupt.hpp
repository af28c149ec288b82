#pragma once
// Ctrl-C (SIGINT) and SIGTERM, the signals `timeout`, systemd and batch schedulers send,
// ask a long command to stop and write what it has: while a StopOnSignal lives, either
// signal sets its flag, and a second one ends the process at once (exit 128 + signal);
// the previous handlers come back when it ends.

#include <atomic>
#include <csignal>

namespace sbcorla::cli {

class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  /// Set once SIGINT or SIGTERM arrived.
  [[nodiscard]] const std::atomic<bool>* flag() const;

 private:
  using Handler = void (*)(int);
  Handler previousInt_;
  Handler previousTerm_;
};

}  // namespace sbcorla::cli
