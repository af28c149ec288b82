#include "run_guard.hpp"
#include "validators.hpp"

#include <fmt/format.h>

#include "sbcorla/util/memory.hpp"

namespace sbcorla::cli {

void addMemoryLimitOption(CLI::App* app, std::optional<double>& megabytes) {
  const auto machine = static_cast<double>(physicalMemoryBytes()) / (1024.0 * 1024.0);
  app->add_option("--memory-limit", megabytes,
                  fmt::format("MB of resident memory the run may hold (default: half the machine's, {:.0f}); past "
                              "it the search stops and writes its best (stopped_by: memory_limit), and large "
                              "bounds give up earlier",
                              kDefaultMemoryShare * machine))
      ->check(positiveFinite());
}

std::uint64_t memoryLimitBytes(const std::optional<double>& megabytes) {
  if (megabytes) return static_cast<std::uint64_t>(*megabytes * 1024.0 * 1024.0);
  return static_cast<std::uint64_t>(kDefaultMemoryShare * static_cast<double>(physicalMemoryBytes()));
}

void BestSoFar::record(const ProgressEvent& event) {
  if (!event.improved || !event.solution) return;
  const std::lock_guard lock(mutex_);
  solution_ = *event.solution;
}

SolveResult BestSoFar::result(const Problem& problem, const Termination& termination) const {
  const std::lock_guard lock(mutex_);
  SolveResult r;
  if (solution_) r.solution = *solution_;
  r.figures = computeFigures(problem, r.solution);
  r.status = r.figures.assigned.empty() ? SolveStatus::Timeout : SolveStatus::Feasible;
  r.stats.elapsedSeconds = termination.elapsed();
  r.stats.stoppedBy = StopReason::MemoryLimit;
  return r;
}

}  // namespace sbcorla::cli
