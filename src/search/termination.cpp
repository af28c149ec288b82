#include "sbcorla/search/termination.hpp"

#include <algorithm>

#include <cmath>
#include <stdexcept>
#include <string>

namespace sbcorla {

Termination& Termination::timeLimit(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds))
    throw std::invalid_argument("time limit must be a finite number of seconds >= 0, got " + std::to_string(seconds));
  seconds_ = seconds;
  return *this;
}

Termination& Termination::iterationLimit(std::uint64_t iterations) {
  iterations_ = iterations;
  return *this;
}

Termination& Termination::cancelOn(const std::atomic<bool>* flag) {
  cancel_ = flag;
  return *this;
}

Termination& Termination::restart() {
  start_ = Clock::now();
  return *this;
}

double Termination::elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

std::optional<StopReason> Termination::check(std::uint64_t iterations) const {
  if (cancel_ && cancel_->load(std::memory_order_relaxed)) return StopReason::Cancelled;
  if (iterations >= iterations_) return StopReason::IterationLimit;
  if (seconds_ && elapsed() >= *seconds_) return StopReason::TimeLimit;
  return std::nullopt;
}

std::optional<double> Termination::remainingSeconds() const {
  if (!seconds_) return std::nullopt;
  return std::max(0.0, *seconds_ - elapsed());
}

}  // namespace sbcorla
