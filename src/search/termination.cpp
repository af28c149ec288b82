#include "sbcorla/search/termination.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "sbcorla/util/memory.hpp"

namespace sbcorla {

namespace {
Termination::Clock::duration toDuration(double seconds) {
  return std::chrono::duration_cast<Termination::Clock::duration>(std::chrono::duration<double>(seconds));
}
}  // namespace

Termination& Termination::timeLimit(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds))
    throw std::invalid_argument(fmt::format("time limit must be a finite number of seconds >= 0, got {}", seconds));
  // Beyond a century a limit is no limit (and would overflow the clock).
  deadline_ = seconds > 3.0e9 ? std::nullopt : std::optional(start_ + toDuration(seconds));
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

Termination& Termination::memoryLimit(std::uint64_t bytes, double pressureShare) {
  if (!(pressureShare > 0 && pressureShare <= 1))
    throw std::invalid_argument(fmt::format("memory pressure share must be in (0, 1], got {}", pressureShare));
  memoryLimit_ = bytes;
  pressureShare_ = pressureShare;
  return *this;
}

const Termination* Termination::nearestMemoryLimit() const {
  const Termination* nearest = nullptr;
  for (const Termination* t = this; t; t = t->parent_)
    if (t->memoryLimit_ && (!nearest || t->memoryLimit_ < nearest->memoryLimit_)) nearest = t;
  return nearest;
}

std::optional<std::uint64_t> Termination::memoryLimitBytes() const {
  const Termination* nearest = nearestMemoryLimit();
  return nearest ? std::optional(nearest->memoryLimit_) : std::nullopt;
}

double Termination::pressureShare() const {
  const Termination* nearest = nearestMemoryLimit();
  return nearest ? nearest->pressureShare_ : kPressureShare;
}

bool Termination::memoryPast(const double* share) const {
  const Termination* nearest = nearestMemoryLimit();
  if (!nearest) return false;
  const double fraction = share ? *share : nearest->pressureShare_;
  return static_cast<double>(residentMemoryBytes()) > fraction * static_cast<double>(nearest->memoryLimit_);
}

bool Termination::memoryPressure() const { return memoryPast(nullptr); }

Termination& Termination::stopWhen(std::function<bool()> predicate) {
  predicate_ = std::move(predicate);
  return *this;
}

Termination Termination::child(double share) const {
  if (!(share >= 0 && share <= 1))
    throw std::invalid_argument(fmt::format("a child termination's share must be in [0, 1], got {}", share));
  Termination c;
  c.parent_ = this;
  if (const auto left = remainingSeconds()) c.deadline_ = Clock::now() + toDuration(share * *left);
  return c;
}

double Termination::elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

bool Termination::cancelled() const {
  for (const Termination* t = this; t; t = t->parent_)
    if ((t->cancel_ && t->cancel_->load(std::memory_order_relaxed)) || (t->predicate_ && t->predicate_())) return true;
  return false;
}

std::optional<StopReason> Termination::checkInherited() const {
  if (cancelled()) return StopReason::Cancelled;
  constexpr double kWhole = 1.0;
  if (memoryPast(&kWhole)) return StopReason::MemoryLimit;
  const auto now = Clock::now();
  for (const Termination* t = this; t; t = t->parent_)
    if (t->deadline_ && now >= *t->deadline_) return StopReason::TimeLimit;
  return std::nullopt;
}

std::optional<StopReason> Termination::check(std::uint64_t iterations) const {
  if (cancelled()) return StopReason::Cancelled;
  if (iterations >= iterations_) return StopReason::IterationLimit;
  return checkInherited();
}

std::optional<double> Termination::remainingSeconds() const {
  std::optional<Clock::time_point> nearest;
  for (const Termination* t = this; t; t = t->parent_)
    if (t->deadline_ && (!nearest || *t->deadline_ < *nearest)) nearest = t->deadline_;
  if (!nearest) return std::nullopt;
  return std::max(0.0, std::chrono::duration<double>(*nearest - Clock::now()).count());
}

}  // namespace sbcorla
