#include "interrupt.hpp"

#include <unistd.h>

namespace sbcorla::cli {

namespace {
std::atomic<bool> gStop{false};
// The first signal asks the run to stop and write its best; a second one, for a user who
// will not wait for that, ends the process at once (only async-signal-safe calls here).
extern "C" void onStopSignal(int signal) {
  if (gStop.exchange(true)) {
    constexpr char kMessage[] = "\nsbcorla: second signal, exiting without writing\n";
    [[maybe_unused]] const auto written = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    ::_exit(128 + signal);
  }
}
}  // namespace

StopOnSignal::StopOnSignal() {
  gStop.store(false);
  previousInt_ = std::signal(SIGINT, onStopSignal);
  previousTerm_ = std::signal(SIGTERM, onStopSignal);
}

StopOnSignal::~StopOnSignal() {
  std::signal(SIGINT, previousInt_);
  std::signal(SIGTERM, previousTerm_);
}

const std::atomic<bool>* StopOnSignal::flag() const { return &gStop; }

}  // namespace sbcorla::cli
