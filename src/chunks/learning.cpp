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
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  plan.chunks = harvestChunks(problem, plan.result.solution);
  const auto chunksDone = Clock::now();
  plan.coalitions = harvestCoalitions(problem, plan.result.solution);
  plan.harvestSeconds = std::chrono::duration<double>(chunksDone - start).count();
  plan.coalitionSeconds = std::chrono::duration<double>(Clock::now() - chunksDone).count();
  return plan;
}

}  // namespace sbcorla
