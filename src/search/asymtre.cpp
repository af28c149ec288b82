#include "sbcorla/search/asymtre.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "sbcorla/search/incumbent.hpp"
#include "sbcorla/search/team_assembler.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla {

namespace {
template <class P>
void addMaxLocalNodes(ParamTable<P>& t) {
  t.add("max_local_nodes", SBCORLA_FIELD(potential.maxLocalNodes), between(1, kMaxLocalNodes),
        "bound on a robot's own nodes per potential solution", "potential-solution size bound");
}
}  // namespace

const ParamTable<CaParams>& caParamTable() {
  static const ParamTable<CaParams> table = [] {
    ParamTable<CaParams> t("ca");
    t.add("trials", SBCORLA_FIELD(trials), anyValue<std::uint64_t>(), "robot orderings to evaluate (0: all n!)");
    addMaxLocalNodes(t);
    return t;
  }();
  return table;
}

const ParamTable<RaParams>& raParamTable() {
  static const ParamTable<RaParams> table = [] {
    ParamTable<RaParams> t("ra");
    t.add("trials", SBCORLA_FIELD(trials), atLeast<std::uint64_t>(1), "random orderings to evaluate", "RA trials");
    t.add("seed", SBCORLA_FIELD(seed), anyValue<std::uint64_t>(), "random seed");
    t.add("unserved_first", SBCORLA_FIELD(unservedFirst), between(0.0, 1.0),
          "while no ordering serves every robot, the share of orderings that take the best one's robots left "
          "unserved first (squeaky wheel); 0: none");
    addMaxLocalNodes(t);
    return t;
  }();
  return table;
}

void CaParams::validate() const { caParamTable().check(*this); }

void RaParams::validate() const { raParamTable().check(*this); }

namespace {

/// The stream of RA's unserved-first orderings (any constant other than an ordering's index).
constexpr std::uint64_t kWheelStream = 0x9e3779b97f4a7c15ULL;

/// What CA and RA share: potential solutions per robot, helper preference, the incumbent
/// (partial solutions too, in the order of solutions).
class AsymtreRun {
 public:
  AsymtreRun(const Problem& p, const PotentialOptions& po, const Termination& t, const ProgressFn& progress,
             std::shared_ptr<const std::vector<PotentialSolution>> given = {})
      : problem_(p),
        team_(p.team),
        termination_(t),
        incumbent_(p, t, progress),
        assembler_(p),
        listed_(given ? std::move(given)
                      : std::make_shared<const std::vector<PotentialSolution>>(enumeratePotentialSolutions(p, po))),
        all_(*listed_) {
    perRobot_ = potentialSolutionsByRobot(team_, all_);
    // Robots with fewer schemas first (the less capable must be served before resources run
    // out); the same order is the helper preference.
    order_.resize(team_.robotCount());
    std::iota(order_.begin(), order_.end(), 0);
    std::stable_sort(order_.begin(), order_.end(),
                     [&](RobotId a, RobotId b) { return team_.schemasOf(a).size() < team_.schemasOf(b).size(); });
    preprocessSeconds_ = termination_.elapsed();
    assembler_.watch(&termination_);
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

  /// Offers what the assembler holds, `served` robots served; a partial solution only when
  /// it could precede the best (most robots served, then cost).
  bool offer(std::size_t served) {
    if (incumbent_.has()) {
      const auto& best = incumbent_.figures();
      if (served < best.assigned.size() || (served == best.assigned.size() && !(assembler_.cost() < best.cost)))
        return false;
    }
    return incumbent_.offer(assembler_.solution());
  }
  void offerWhileFirst(std::size_t served) {
    constexpr double kEvery = 0.5;  // seconds
    const double now = termination_.elapsed();
    if (now < nextOffer_) return;
    nextOffer_ = now + kEvery;
    if (now >= kEvery) offer(served);
  }
  [[nodiscard]] bool complete() const {
    return incumbent_.has() && incumbent_.figures().assigned.size() == team_.robotCount();
  }
  /// Serves what it can of `robots` in this order with `assign(robot)`, from position
  /// `from` on. Stops at the first failure once a complete solution is known (a partial one
  /// cannot precede it), otherwise goes on past failures. Returns the first failed position
  /// (robots.size() when none), after calling `reached(i)` for every position i before it.
  template <class Assign, class Reached>
  std::size_t serve(const std::vector<RobotId>& robots, std::size_t from, std::size_t& served, Assign&& assign,
                    Reached&& reached) {
    std::size_t failedAt = robots.size();
    const bool partial = !complete();
    for (std::size_t i = from; i < robots.size(); ++i) {
      if (termination_.checkInherited()) break;
      if (assign(robots[i])) {
        ++served;
        if (failedAt == robots.size()) reached(i);
        // Until a first ordering ends, what it has served so far is the best plan known:
        // offered every half second, so that progress shows it (one ordering at a thousand
        // robots of B takes minutes). A later offer of the same ordering serves more.
        if (firstOrdering_) offerWhileFirst(served);
        continue;
      }
      if (assembler_.interrupted()) break;
      if (failedAt == robots.size()) failedAt = i;
      if (!partial) break;
    }
    firstOrdering_ = false;
    return failedAt;
  }
  /// Why the last ordering was cut short, if it was.
  [[nodiscard]] std::optional<StopReason> interruption() const {
    return assembler_.interrupted() ? termination_.checkInherited().value_or(StopReason::Cancelled)
                                    : termination_.checkInherited();
  }

  SolveResult finish(bool exhausted, std::optional<StopReason> stop) {
    SolveResult r = incumbent_.result(exhausted ? SolveStatus::Infeasible : SolveStatus::Timeout,
                                      stop.value_or(StopReason::Completed));
    r.stats.extra["potential_solutions"] = all_.size();
    r.stats.extra["preprocess_s"] = preprocessSeconds_;
    r.stats.preprocessSeconds = preprocessSeconds_;
    return r;
  }

  [[nodiscard]] std::uint64_t iterations() const { return incumbent_.stats().iterations; }

  const Problem& problem_;
  const Team& team_;
  const Termination& termination_;
  Incumbent incumbent_;
  TeamAssembler assembler_;
  std::shared_ptr<const std::vector<PotentialSolution>> listed_;
  const std::vector<PotentialSolution>& all_;
  double preprocessSeconds_ = 0;  // steps 1-2: potential solutions listed and given to robots
  double nextOffer_ = 0;          // when the first ordering offers what it served next
  bool firstOrdering_ = true;     // serve() has not returned yet
  std::vector<std::vector<std::uint32_t>> perRobot_;
  std::vector<RobotId> order_;
};

}  // namespace

namespace {
std::string orderingsSummary(const SolveResult& r) {
  return fmt::format("first solution {}, {} orderings in {:.3f} s ({}), {} potential solutions",
                     firstSolutionText(r.stats), r.stats.iterations, r.stats.elapsedSeconds,
                     stopReasonName(r.stats.stoppedBy), r.stats.extra.value("potential_solutions", 0));
}
}  // namespace

std::string CaSolver::summary(const SolveResult& result) const { return orderingsSummary(result); }
std::string RaSolver::summary(const SolveResult& result) const { return orderingsSummary(result); }

CaSolver::CaSolver(CaParams params) : params_(std::move(params)) { params_.validate(); }

SolveResult CaSolver::solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) {
  AsymtreRun run(problem, params_.potential, termination, progress, params_.potentials);
  // The robots to order: all of them, or those the base solution does not serve.
  std::vector<RobotId> pending = run.order_;
  if (params_.base) {
    const SolutionFigures base = computeFigures(problem, *params_.base);
    run.assembler_.adopt(*params_.base, base.assigned);
    std::erase_if(pending, [&](RobotId r) { return run.assembler_.served(r); });
  }
  const std::size_t n = pending.size();
  const std::size_t baseServed = problem.team.robotCount() - n;  // by the base solution
  std::vector<std::size_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::vector<TeamAssembler::Mark> marks(n + 1);
  marks[0] = run.assembler_.mark();
  std::size_t valid = 0;  // leading positions whose assignment is in the assembler
  double covered = 0;     // orderings evaluated or skipped as sharing a failed prefix
  const std::uint64_t trials = params_.trials;
  std::optional<StopReason> stop;
  bool exhausted = false;
  std::vector<RobotId> ordering(n);
  while (true) {
    if ((stop = termination.check(run.iterations()))) break;
    if (trials && run.iterations() >= trials) {
      stop = StopReason::IterationLimit;
      break;
    }
    run.assembler_.rollback(marks[valid]);
    for (std::size_t i = 0; i < n; ++i) ordering[i] = pending[perm[i]];
    std::size_t served = baseServed + valid;
    const std::size_t failedAt = run.serve(
        ordering, valid, served, [&](RobotId r) { return run.assignGreedy(r); },
        [&](std::size_t i) { marks[i + 1] = run.assembler_.mark(); });
    run.offer(served);
    if ((stop = run.interruption())) break;  // the ordering was cut short: what it served is offered
    valid = failedAt;
    run.incumbent_.tick();
    if (failedAt == n) {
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
  // The squeaky wheel's orderings and choices have a stream of their own: RA's own orderings
  // draw from the main stream as they would without them.
  Rng wheel = rng.split(kWheelStream);
  std::vector<RobotId> bestOrder;  // of the best partial solution, while no solution is complete
  std::vector<char> servedNow(problem.team.robotCount()), bestServed;
  const auto empty = run.assembler_.mark();
  std::optional<StopReason> stop;
  std::uint64_t squeaks = 0;
  while (run.iterations() < params_.trials) {
    if ((stop = termination.check(run.iterations()))) break;
    run.assembler_.rollback(empty);
    const bool squeak = !bestOrder.empty() && !run.complete() && wheel.chance(params_.unservedFirst);
    std::vector<RobotId> order;
    if (squeak) {  // the robots the best left unserved first, in a random order; the others as they were
      for (RobotId r : bestOrder)
        if (!bestServed[r]) order.push_back(r);
      wheel.shuffle(order);
      for (RobotId r : bestOrder)
        if (bestServed[r]) order.push_back(r);
      ++squeaks;
    } else {
      order = run.order_;
      rng.shuffle(order);
    }
    std::fill(servedNow.begin(), servedNow.end(), 0);
    std::size_t served = 0;
    // Past a failure (a partial solution, while none is complete) the choices come from a
    // stream of their own, so that the main stream, and every complete solution, stay as
    // they are without partial solutions.
    std::optional<Rng> past;
    run.serve(
        order, 0, served,
        [&](RobotId r) {
          const bool ok = squeak ? run.assignRandom(r, wheel)
                          : past ? run.assignRandom(r, *past)
                                 : run.assignRandom(r, rng);
          if (ok) servedNow[r] = 1;
          if (!ok && !squeak && !past) past = rng.split(run.iterations());
          return ok;
        },
        [](std::size_t) {});
    if (run.offer(served) && served < problem.team.robotCount() && params_.unservedFirst > 0) {
      bestOrder = order;
      bestServed = servedNow;
    }
    if ((stop = run.interruption())) break;
    run.incumbent_.tick();
  }
  SolveResult r = run.finish(false, stop ? stop : std::optional<StopReason>(StopReason::IterationLimit));
  if (!stop) r.stats.stoppedBy = StopReason::IterationLimit;
  r.stats.extra["orderings_evaluated"] = r.stats.iterations;
  r.stats.extra["unserved_first_orderings"] = squeaks;
  r.stats.extra["seed"] = params_.seed;
  return r;
}

}  // namespace sbcorla
