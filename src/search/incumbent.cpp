#include "sbcorla/search/incumbent.hpp"

namespace sbcorla {

namespace {
constexpr double kReportEverySeconds = 0.5;
}

Incumbent::Incumbent(const Problem& problem, const Termination& termination, ProgressFn progress)
    : problem_(problem), termination_(termination), progress_(std::move(progress)) {
  figures_ = computeFigures(problem_, solution_);
}

bool Incumbent::offer(const TeamSolution& solution) { return offer(solution, computeFigures(problem_, solution)); }

bool Incumbent::offer(const TeamSolution& solution, const SolutionFigures& figures,
                      std::optional<double> foundAtSeconds) {
  if (figures.assigned.empty() || (has_ && !isBetter(figures, figures_))) return false;
  solution_ = solution;
  figures_ = figures;
  stats_.bestSolutionSeconds = foundAtSeconds.value_or(termination_.elapsed());
  if (!has_) stats_.firstSolutionSeconds = stats_.bestSolutionSeconds;
  has_ = true;
  ++stats_.improvements;
  report(true);
  return true;
}

void Incumbent::tick() {
  ++stats_.iterations;
  if (progress_ && termination_.elapsed() >= nextReport_) {
    nextReport_ = termination_.elapsed() + kReportEverySeconds;
    report(false);
  }
}

void Incumbent::report(bool improved) const {
  if (!progress_) return;
  ProgressEvent e;
  e.elapsedSeconds = termination_.elapsed();
  e.iterations = stats_.iterations;
  e.improved = improved;
  e.best = has_ ? &figures_ : nullptr;
  e.solution = has_ ? &solution_ : nullptr;
  progress_(e);
}

SolveResult Incumbent::result(SolveStatus none, StopReason stoppedBy) const {
  SolveResult r;
  r.solution = solution_;
  r.figures = figures_;
  r.stats = stats_;
  r.stats.elapsedSeconds = termination_.elapsed();
  r.stats.stoppedBy = stoppedBy;
  r.status = has_ ? SolveStatus::Feasible : none;
  return r;
}

}  // namespace sbcorla
