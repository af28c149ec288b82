#include "sbcorla/search/asymtre.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "sbcorla/search/team_assembler.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla {

void CaParams::validate() const {
  if (potential.maxLocalNodes < 1)
    throw std::invalid_argument("potential-solution size bound must be >= 1, got " +
                                std::to_string(potential.maxLocalNodes));
}

void RaParams::validate() const {
  if (trials < 1) throw std::invalid_argument("RA trials must be >= 1, got 0");
  if (potential.maxLocalNodes < 1)
    throw std::invalid_argument("potential-solution size bound must be >= 1, got " +
                                std::to_string(potential.maxLocalNodes));
}

namespace {

/// What CA and RA share: potential solutions per robot, helper preference, bookkeeping
/// of the best complete solution.
class AsymtreRun {
 public:
  AsymtreRun(const Problem& p, const PotentialOptions& po, const Termination& t, const ProgressFn& progress)
      : problem_(p), team_(p.team), termination_(t), progress_(progress), assembler_(p) {
    all_ = enumeratePotentialSolutions(p, po);
    perRobot_.resize(team_.robotCount());
    for (RobotId r = 0; r < team_.robotCount(); ++r) perRobot_[r] = potentialSolutionsFor(team_, r, all_);
    // Robots with fewer schemas first (the less capable must be served before resources run
    // out); the same order is the helper preference.
    order_.resize(team_.robotCount());
    std::iota(order_.begin(), order_.end(), 0);
    std::stable_sort(order_.begin(), order_.end(), [&](RobotId a, RobotId b) {
      return team_.schemasOf(a).size() < team_.schemasOf(b).size();
    });
    preprocessSeconds_ = termination_.elapsed();
  }

  /// CA's choice for one robot: the assignable potential solution adding the least cost.
  bool assignGreedy(RobotId r) {
    const double before = assembler_.cost();
    // Candidates by a lower bound of what they add; once the bound passes the best found,
    // nothing later can win (ties go to the earlier potential solution, as without bounds).
    std::vector<std::pair<double, std::uint32_t>> candidates;
    for (auto idx : perRobot_[r]) candidates.emplace_back(assembler_.lowerBound(r, all_[idx]), idx);
    std::sort(candidates.begin(), candidates.end());
    double best = std::numeric_limits<double>::infinity();
    std::int64_t choice = -1;
    for (const auto& [lb, idx] : candidates) {
      if (lb > best + 1e-12 || (lb > best - 1e-12 && static_cast<std::int64_t>(idx) > choice)) continue;
      const auto m = assembler_.mark();
      if (!assembler_.assign(r, all_[idx], order_)) continue;
      const double added = assembler_.cost() - before;
      assembler_.rollback(m);
      if (added < best - 1e-12 || (added < best + 1e-12 && static_cast<std::int64_t>(idx) < choice))
        best = added, choice = idx;
    }
    return choice >= 0 && assembler_.assign(r, all_[static_cast<std::size_t>(choice)], order_);
  }

  /// RA's choice: the first assignable potential solution in a random order.
  bool assignRandom(RobotId r, Rng& rng) {
    auto candidates = perRobot_[r];
    rng.shuffle(candidates);
    for (auto idx : candidates)
      if (assembler_.assign(r, all_[idx], order_)) return true;
    return false;
  }

  void offerComplete() {
    SolutionFigures f = computeFigures(problem_, assembler_.solution());
    const bool improved = !best_ || isBetter(f, *bestFigures_);
    if (improved) {
      best_ = assembler_.solution();
      bestFigures_ = f;
      stats_.bestSolutionSeconds = termination_.elapsed();
      if (stats_.firstSolutionSeconds < 0) stats_.firstSolutionSeconds = stats_.bestSolutionSeconds;
      ++stats_.improvements;
    }
    if (improved && progress_) report(true);
  }

  void report(bool improved) {
    if (!progress_) return;
    ProgressEvent e;
    e.elapsedSeconds = termination_.elapsed();
    e.iterations = stats_.iterations;
    e.improved = improved;
    e.best = bestFigures_ ? &*bestFigures_ : nullptr;
    e.solution = best_ ? &*best_ : nullptr;
    progress_(e);
  }

  void tick() {
    ++stats_.iterations;
    if (progress_ && termination_.elapsed() >= nextReport_) {
      nextReport_ = termination_.elapsed() + 0.5;
      report(false);
    }
  }

  SolveResult finish(bool exhausted, std::optional<StopReason> stop) {
    SolveResult r;
    r.stats = stats_;
    r.stats.elapsedSeconds = termination_.elapsed();
    r.stats.stoppedBy = stop.value_or(StopReason::Completed);
    r.stats.extra["potential_solutions"] = all_.size();
    r.stats.extra["preprocess_s"] = preprocessSeconds_;
    if (best_) {
      r.solution = *best_;
      r.figures = *bestFigures_;
      r.status = SolveStatus::Feasible;
    } else {
      r.figures = computeFigures(problem_, r.solution);
      r.status = exhausted ? SolveStatus::Infeasible : SolveStatus::Timeout;
    }
    return r;
  }

  const Problem& problem_;
  const Team& team_;
  const Termination& termination_;
  const ProgressFn& progress_;
  TeamAssembler assembler_;
  std::vector<PotentialSolution> all_;
  double preprocessSeconds_ = 0;  // steps 1-2: potential solutions listed and given to robots
  std::vector<std::vector<std::uint32_t>> perRobot_;
  std::vector<RobotId> order_;
  std::optional<TeamSolution> best_;
  std::optional<SolutionFigures> bestFigures_;
  SolveStats stats_;
  double nextReport_ = 0.5;
};

}  // namespace

CaSolver::CaSolver(CaParams params) : params_(params) { params_.validate(); }

SolveResult CaSolver::solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) {
  AsymtreRun run(problem, params_.potential, termination, progress);
  // The robots to order: all of them, or those the base solution does not serve.
  std::vector<RobotId> pending = run.order_;
  if (params_.base) {
    const SolutionFigures base = computeFigures(problem, *params_.base);
    run.assembler_.adopt(*params_.base, base.assigned);
    std::erase_if(pending, [&](RobotId r) { return run.assembler_.served(r); });
  }
  const std::size_t n = pending.size();
  std::vector<std::size_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::vector<TeamAssembler::Mark> marks(n + 1);
  marks[0] = run.assembler_.mark();
  std::size_t valid = 0;  // leading positions whose assignment is in the assembler
  double covered = 0;     // orderings evaluated or skipped as sharing a failed prefix
  const std::uint64_t trials = params_.trials;
  std::optional<StopReason> stop;
  bool exhausted = false;
  while (true) {
    if ((stop = termination.check(run.stats_.iterations))) break;
    if (trials && run.stats_.iterations >= trials) {
      stop = StopReason::IterationLimit;
      break;
    }
    run.assembler_.rollback(marks[valid]);
    std::size_t failedAt = n;
    for (std::size_t i = valid; i < n; ++i) {
      if (!run.assignGreedy(pending[perm[i]])) {
        failedAt = i;
        break;
      }
      marks[i + 1] = run.assembler_.mark();
    }
    valid = failedAt;
    run.tick();
    if (failedAt == n) {
      run.offerComplete();
      covered += 1;
    } else {
      // Every ordering with this prefix fails at the same robot: skip them all.
      std::sort(perm.begin() + static_cast<std::ptrdiff_t>(failedAt) + 1, perm.end(), std::greater<>());
      covered += std::tgamma(static_cast<double>(n - failedAt - 1) + 1);
    }
    const auto old = perm;
    if (!std::next_permutation(perm.begin(), perm.end())) {
      exhausted = true;
      break;
    }
    std::size_t d = 0;
    while (d < n && perm[d] == old[d]) ++d;
    valid = std::min(valid, d);
  }
  SolveResult r = run.finish(exhausted, exhausted ? std::nullopt : stop);
  r.stats.extra["orderings_evaluated"] = r.stats.iterations;
  r.stats.extra["orderings_covered"] = covered;
  return r;
}

RaSolver::RaSolver(RaParams params) : params_(params) { params_.validate(); }

SolveResult RaSolver::solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) {
  AsymtreRun run(problem, params_.potential, termination, progress);
  Rng rng(params_.seed);
  const auto empty = run.assembler_.mark();
  std::optional<StopReason> stop;
  while (run.stats_.iterations < params_.trials) {
    if ((stop = termination.check(run.stats_.iterations))) break;
    run.assembler_.rollback(empty);
    auto order = run.order_;
    rng.shuffle(order);
    bool ok = true;
    for (RobotId r : order)
      if (!run.assignRandom(r, rng)) {
        ok = false;
        break;
      }
    run.tick();
    if (ok) run.offerComplete();
  }
  SolveResult r = run.finish(false, stop ? stop : std::optional<StopReason>(StopReason::IterationLimit));
  if (!stop) r.stats.stoppedBy = StopReason::IterationLimit;
  r.stats.extra["orderings_evaluated"] = r.stats.iterations;
  r.stats.extra["seed"] = params_.seed;
  return r;
}

}  // namespace sbcorla
