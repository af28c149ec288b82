#include "sbcorla/search/solver.hpp"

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

namespace {
std::string_view stopName(StopReason r) {
  switch (r) {
    case StopReason::Completed: return "completed";
    case StopReason::TimeLimit: return "time_limit";
    case StopReason::IterationLimit: return "iteration_limit";
    case StopReason::Cancelled: return "cancelled";
  }
  return "?";
}
}  // namespace

nlohmann::json SolveStats::toJson() const {
  nlohmann::json j = nlohmann::json::object();
  j["first_solution_s"] = firstSolutionSeconds >= 0 ? nlohmann::json(firstSolutionSeconds) : nlohmann::json(nullptr);
  j["best_solution_s"] = bestSolutionSeconds >= 0 ? nlohmann::json(bestSolutionSeconds) : nlohmann::json(nullptr);
  j["elapsed_s"] = elapsedSeconds;
  j["iterations"] = iterations;
  j["improvements"] = improvements;
  j["stopped_by"] = std::string(stopName(stoppedBy));
  for (const auto& [k, v] : extra.items()) j[k] = v;
  return j;
}

}  // namespace sbcorla
