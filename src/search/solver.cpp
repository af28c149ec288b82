#include "sbcorla/search/solver.hpp"

#include "sbcorla/util/memory.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace sbcorla {

std::string_view statusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::Optimal: return "optimal";
    case SolveStatus::Feasible: return "feasible";
    case SolveStatus::Infeasible: return "infeasible";
    case SolveStatus::Timeout: return "timeout";
  }
  return "?";
}

std::string_view stopReasonName(StopReason r) {
  switch (r) {
    case StopReason::Completed: return "completed";
    case StopReason::TimeLimit: return "time_limit";
    case StopReason::IterationLimit: return "iteration_limit";
    case StopReason::Cancelled: return "cancelled";
    case StopReason::MemoryLimit: return "memory_limit";
  }
  return "?";
}

std::string firstSolutionText(const SolveStats& stats) {
  return stats.firstSolutionSeconds >= 0 ? fmt::format("{:.4f} s", stats.firstSolutionSeconds) : std::string("none");
}

std::string Solver::summary(const SolveResult& result) const {
  return fmt::format("first solution {}, {} iterations in {:.3f} s ({})", firstSolutionText(result.stats),
                     result.stats.iterations, result.stats.elapsedSeconds, stopReasonName(result.stats.stoppedBy));
}

std::optional<double> relativeGap(const SolutionFigures& figures, const std::optional<SolutionBound>& bound) {
  if (!bound || !bound->costLower || bound->assignedUpper != figures.assigned.size()) return std::nullopt;
  if (figures.cost <= 0) return 0.0;
  // Costs within 1e-9 of the larger are equal (docs/model.md, 3.7): sums in another order
  // must not leave a gap of 1e-16.
  if (figures.cost - *bound->costLower <= 1e-9 * std::max(1.0, figures.cost)) return 0.0;
  return std::max(0.0, (figures.cost - *bound->costLower) / figures.cost);
}

nlohmann::json SolveStats::toJson() const {
  nlohmann::json j = nlohmann::json::object();
  j["first_solution_s"] = firstSolutionSeconds >= 0 ? nlohmann::json(firstSolutionSeconds) : nlohmann::json(nullptr);
  j["best_solution_s"] = bestSolutionSeconds >= 0 ? nlohmann::json(bestSolutionSeconds) : nlohmann::json(nullptr);
  j["elapsed_s"] = elapsedSeconds;
  j["iterations"] = iterations;
  j["improvements"] = improvements;
  j["stopped_by"] = std::string(stopReasonName(stoppedBy));
  for (const auto& [k, v] : extra.items()) j[k] = v;
  if (!skipped.empty()) j["skipped"] = skipped;
  return j;
}

ResourceBudget budgetOf(const Termination& termination) {
  ResourceBudget b;
  b.seconds = termination.remainingSeconds();
  if (const auto limit = termination.memoryLimitBytes()) {
    const auto usable = static_cast<std::uint64_t>(termination.pressureShare() * static_cast<double>(*limit));
    const std::uint64_t held = residentMemoryBytes();
    b.bytes = usable > held ? usable - held : 0;
  }
  return b;
}

}  // namespace sbcorla
