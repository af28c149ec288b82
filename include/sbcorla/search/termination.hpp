#pragma once
/// @file termination.hpp
/// @brief When a search must stop: a time limit, an iteration budget and a cancellation
/// flag, any of which ends it (like OMPL's PlannerTerminationCondition).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>

namespace sbcorla {

/// @brief Why a search stopped.
enum class StopReason : unsigned char { Completed, TimeLimit, IterationLimit, Cancelled };

/// @brief The composition of every stop criterion set; none set means "run to completion".
/// The clock starts at construction or at `restart()`.
class Termination {
 public:
  using Clock = std::chrono::steady_clock;

  Termination() : start_(Clock::now()) {}

  /// @brief Stop after `seconds` of wall-clock time (must be >= 0).
  Termination& timeLimit(double seconds);
  /// @brief Stop after `iterations` units of work (orderings, generations, ...).
  Termination& iterationLimit(std::uint64_t iterations);
  /// @brief Stop as soon as `*flag` becomes true (e.g. set by a signal handler).
  Termination& cancelOn(const std::atomic<bool>* flag);
  /// @brief Restarts the clock.
  Termination& restart();

  /// @brief The reason to stop now, given the work done, or nullopt to go on.
  [[nodiscard]] std::optional<StopReason> check(std::uint64_t iterations) const;
  [[nodiscard]] bool shouldStop(std::uint64_t iterations) const { return check(iterations).has_value(); }
  /// @brief Seconds since the clock started.
  [[nodiscard]] double elapsed() const;
  /// @brief Seconds left before the time limit (never below 0), or nullopt without one.
  [[nodiscard]] std::optional<double> remainingSeconds() const;
  /// @brief Whether the cancellation flag is set.
  [[nodiscard]] bool cancelled() const { return cancel_ && cancel_->load(); }

 private:
  Clock::time_point start_;
  std::optional<double> seconds_;
  std::uint64_t iterations_ = std::numeric_limits<std::uint64_t>::max();
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace sbcorla
