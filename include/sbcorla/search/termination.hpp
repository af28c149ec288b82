#pragma once
/// @file termination.hpp
/// @brief When a search must stop: a time limit, an iteration budget and a cancellation
/// flag, any of which ends it (like OMPL's PlannerTerminationCondition), composed with a
/// parent's: a child stops when its parent stops.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>

namespace sbcorla {

/// @brief Why a search stopped.
enum class StopReason : unsigned char { Completed, TimeLimit, IterationLimit, Cancelled, MemoryLimit };

/// @brief The composition of every stop criterion set; none set means "run to completion".
/// The clock starts at construction (a child's too: its time limit counts from then).
class Termination {
 public:
  using Clock = std::chrono::steady_clock;

  Termination() : start_(Clock::now()) {}

  /// @brief Stop `seconds` of wall-clock time after the clock started (finite, >= 0).
  Termination& timeLimit(double seconds);
  /// @brief Stop after `iterations` units of work (orderings, generations, ...).
  Termination& iterationLimit(std::uint64_t iterations);
  /// @brief Stop as soon as `*flag` becomes true (e.g. set by a signal handler).
  Termination& cancelOn(const std::atomic<bool>* flag);
  /// @brief Stop (StopReason::MemoryLimit) once this process's resident memory passes
  /// `bytes` (0: no limit). Large structures also ask memoryPressure() before they grow:
  /// past `pressureShare` (in (0, 1]) of the limit they give up.
  Termination& memoryLimit(std::uint64_t bytes, double pressureShare = kPressureShare);
  /// @brief Whether resident memory passed the pressure share of the nearest memory limit
  /// of this one or its ancestors (false without one): where a phase gives up its
  /// structure before the whole search must stop.
  [[nodiscard]] bool memoryPressure() const;
  /// @brief The nearest memory limit of this one or its ancestors, or nullopt without one.
  [[nodiscard]] std::optional<std::uint64_t> memoryLimitBytes() const;
  /// @brief The pressure share of that nearest limit (kPressureShare without one).
  [[nodiscard]] double pressureShare() const;
  /// @brief The default share of the memory limit at which memoryPressure() says yes.
  static constexpr double kPressureShare = 0.75;
  /// @brief Stop (as cancelled) as soon as `predicate` returns true. It is polled wherever
  /// the flag is, from every thread a search uses, so it must be cheap and thread-safe
  /// (e.g. a memory check, or a test's deterministic "stop at the k-th poll").
  Termination& stopWhen(std::function<bool()> predicate);

  /// @brief A termination for a sub-search: it stops when this one stops (time limit or
  /// cancellation, checked directly, with no thread in between), and, when this one has a
  /// time limit, after `share` (in [0, 1]) of the time it has left now. Its clock starts
  /// now; its iteration budget, cancellation flag and further time limit are its own (none
  /// until set). This termination must outlive the child.
  [[nodiscard]] Termination child(double share = 1.0) const;

  /// @brief The reason to stop now, given the work done, or nullopt to go on.
  [[nodiscard]] std::optional<StopReason> check(std::uint64_t iterations) const;
  [[nodiscard]] bool shouldStop(std::uint64_t iterations) const { return check(iterations).has_value(); }
  /// @brief Stopped by time or cancellation, whatever the iterations (what a child
  /// inherits; what a long step polls inside one unit of work).
  [[nodiscard]] std::optional<StopReason> checkInherited() const;
  /// @brief Seconds since the clock started.
  [[nodiscard]] double elapsed() const;
  /// @brief Seconds left before the nearest time limit of this one or its ancestors (never
  /// below 0), or nullopt without one.
  [[nodiscard]] std::optional<double> remainingSeconds() const;
  /// @brief Whether this one's or an ancestor's cancellation flag is set.
  [[nodiscard]] bool cancelled() const;

 private:
  Clock::time_point start_;
  std::optional<Clock::time_point> deadline_;
  std::uint64_t iterations_ = std::numeric_limits<std::uint64_t>::max();
  const std::atomic<bool>* cancel_ = nullptr;
  std::function<bool()> predicate_;
  std::uint64_t memoryLimit_ = 0;
  double pressureShare_ = kPressureShare;
  /// The one of this one and its ancestors with the smallest memory limit (null: none).
  [[nodiscard]] const Termination* nearestMemoryLimit() const;
  /// Resident memory past `share` (or, when null, the pressure share) of the nearest limit.
  [[nodiscard]] bool memoryPast(const double* share) const;
  const Termination* parent_ = nullptr;
};

}  // namespace sbcorla
