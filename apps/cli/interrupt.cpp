#include "interrupt.hpp"

namespace sbcorla::cli {

namespace {
std::atomic<bool> gStop{false};
extern "C" void onStopSignal(int) { gStop.store(true); }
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
