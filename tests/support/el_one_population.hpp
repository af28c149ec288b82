#pragma once
// EL of one population as it was before islands: a test's reference (el_one_population.cpp).

#include <vector>

#include "sbcorla/evolve/el_params.hpp"
#include "sbcorla/search/solver.hpp"

namespace sbcorla::test {

class OnePopulationEl {
 public:
  explicit OnePopulationEl(ElParams params) : params_(params) {}
  void setHooks(SearchHooks hooks) { hooks_ = std::move(hooks); }
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {});
  [[nodiscard]] const std::vector<GenerationReport>& trace() const { return trace_; }

 private:
  ElParams params_;
  SearchHooks hooks_;
  std::vector<GenerationReport> trace_;
};

}  // namespace sbcorla::test
