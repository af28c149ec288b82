#pragma once
// What every long command shares about running out: the memory budget it passes to the
// search (--memory-limit), and the best solution it reported, kept for the case where
// memory runs out anyway (std::bad_alloc), so that what was found is still written.

#include <mutex>
#include <optional>

#include <CLI/CLI.hpp>

#include "sbcorla/search/solver.hpp"

namespace sbcorla::cli {

/// The share of the machine's memory a run may hold by default.
inline constexpr double kDefaultMemoryShare = 0.5;

/// Adds --memory-limit MB (default: half the machine's memory) to `app`.
void addMemoryLimitOption(CLI::App* app, std::optional<double>& megabytes);
/// The limit in bytes for Termination::memoryLimit (the default when not given; 0 when
/// the machine's memory cannot be read).
std::uint64_t memoryLimitBytes(const std::optional<double>& megabytes);

/// The last improvement a search reported through its progress events (thread-safe).
class BestSoFar {
 public:
  void record(const ProgressEvent& event);
  /// A result holding it (Feasible, stopped by the memory limit), or the empty solution.
  SolveResult result(const Problem& problem, const Termination& termination) const;

 private:
  mutable std::mutex mutex_;
  std::optional<TeamSolution> solution_;
};

}  // namespace sbcorla::cli
