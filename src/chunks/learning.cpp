#include "sbcorla/chunks/learning.hpp"

#include <chrono>

#include "sbcorla/chunks/harvest.hpp"

namespace sbcorla {

LearnedPlan learnFrom(Solver& teacher, const Problem& problem, const Termination& termination,
                      const ProgressFn& progress) {
  LearnedPlan plan;
  plan.result = teacher.solve(problem, termination, progress);
  plan.check = validate(problem, plan.result.solution);
  if (!plan.check.valid()) return plan;
  const auto start = std::chrono::steady_clock::now();
  plan.chunks = harvestChunks(problem, plan.result.solution);
  plan.coalitions = harvestCoalitions(problem, plan.result.solution);
  plan.harvestSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return plan;
}

}  // namespace sbcorla
