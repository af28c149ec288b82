#include "sbcorla/portfolio/hybrid.hpp"

#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"

namespace sbcorla {

const ParamTable<HybridParams>& hybridParamTable() {
  static const ParamTable<HybridParams> table = [] {
    ParamTable<HybridParams> t("hybrid");
    t.add("seed", SBCORLA_FIELD(seed), anyValue<std::uint64_t>(), "seed of the stochastic members");
    t.addNames("members", SBCORLA_FIELD(members), "members by algorithm name");
    t.add("gap", SBCORLA_FIELD(gap), between(0.0, 1.0, false, true), "relative gap at which the exact member may stop",
          "hybrid: gap");
    t.addText("start", SBCORLA_FIELD(startFile),
              "a solution file the members that take a start begin from (empty: none)");
    t.add("prior_strength", SBCORLA_FIELD(priorStrength), above(0.0),
          "for the chunk searches: pseudo-observations of a chunk's declared success against its record",
          "prior strength");
    t.rule([](const HybridParams& p) {
      if (p.members.empty()) throw std::invalid_argument("hybrid: at least one member is needed");
      for (const std::string& m : p.members) {
        const SolverEntry* e = findSolver(m);
        if (!e) throw std::invalid_argument("hybrid: unknown member '" + m + "'");
        if (!e->can.portfolioMember) throw std::invalid_argument("hybrid: " + m + " cannot be a member");
      }
      if (!p.memberParams.is_object()) throw std::invalid_argument("hybrid: member parameters must be a JSON object");
      for (const auto& [name, keys] : p.memberParams.items())
        if (std::find(p.members.begin(), p.members.end(), name) == p.members.end())
          throw std::invalid_argument("hybrid: parameters given for " + name + ", which is not a member (members: " +
                                      fmt::format("{}", fmt::join(p.members, ", ")) + ")");
    });
    return t;
  }();
  return table;
}

void HybridParams::validate() const { hybridParamTable().check(*this); }

std::string HybridSolver::summary(const SolveResult& r) const {
  std::string members;
  for (const auto& [name, m] : r.stats.extra["members"].items())
    members += fmt::format("{}{} {} ({} assigned, cost {:.10g})", members.empty() ? "" : "; ", name,
                           m["status"].get<std::string>(), m["assigned"].get<std::size_t>(), m["cost"].get<double>());
  const std::string bound =
      r.bound && r.bound->costLower
          ? fmt::format(", cost bound {:.10g}, gap {:.4g}%", *r.bound->costLower, 100 * r.stats.extra.value("gap", 1.0))
          : std::string();
  return fmt::format("best from {} (first solution {}, {:.3f} s in all{}); members: {}",
                     r.stats.bestFrom.empty() ? std::string("none") : r.stats.bestFrom, firstSolutionText(r.stats),
                     r.stats.elapsedSeconds, bound, members);
}

HybridSolver::HybridSolver(HybridParams params, std::shared_ptr<LearnedStore> store)
    : params_(std::move(params)), store_(std::move(store)) {
  params_.validate();
}

namespace {

struct Member {
  std::string name;
  std::unique_ptr<Solver> solver;
  SolveResult result;
  std::exception_ptr error;
  bool outOfMemory = false;  // its best so far is what it offered to the shared best
  std::string skipped;       // why its estimate did not fit the budget (then it did not run)
};

/// The portfolio's shared best, the log of its improvements, and progress to the caller.
class SharedBest {
 public:
  SharedBest(const Termination& termination, const ProgressFn& progress)
      : termination_(termination), progress_(progress) {}

  void offer(const std::string& source, const SolutionFigures& figures, const TeamSolution* solution) {
    const std::lock_guard lock(mutex_);
    if (have_ && !isBetter(figures, figures_)) return;
    figures_ = figures;
    if (solution) solution_ = *solution, solutionFigures_ = figures, source_ = source;
    have_ = true;
    const double t = termination_.elapsed();
    log_.push_back({{"t", t}, {"source", source}, {"assigned", figures.assigned.size()}, {"cost", figures.cost}});
    if (progress_) progress_({t, 0, true, &figures_, source, solution ? &solution_ : nullptr});
  }

  [[nodiscard]] std::string source() const {
    const std::lock_guard lock(mutex_);
    return source_;
  }

  std::optional<TeamSolution> solution() const {
    const std::lock_guard lock(mutex_);
    if (!have_ || solution_.empty()) return std::nullopt;
    return solution_;
  }

  /// The figures of solution() as offered with it (after the members have ended).
  [[nodiscard]] const SolutionFigures& solutionFigures() const { return solutionFigures_; }

  [[nodiscard]] const nlohmann::json& log() const { return log_; }  // after the members have ended

 private:
  const Termination& termination_;
  const ProgressFn& progress_;
  mutable std::mutex mutex_;
  SolutionFigures figures_;
  TeamSolution solution_;
  SolutionFigures solutionFigures_;
  std::string source_;  // who offered solution_
  bool have_ = false;
  nlohmann::json log_ = nlohmann::json::array();
};

}  // namespace

SolveResult HybridSolver::solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) {
  std::vector<Member> members;
  for (const std::string& name : params_.members) {
    const SolverEntry& entry = *findSolver(name);
    if (entry.store == StoreUse::Requires && !store_) continue;
    nlohmann::json p = entry.asMember;
    if (entry.accepts("seed")) p["seed"] = params_.seed;
    if (entry.accepts("gap") && params_.gap > 0) p["gap"] = params_.gap;
    if (entry.accepts("start") && !params_.startFile.empty()) p["start"] = params_.startFile;
    if (entry.accepts("prior_strength")) p["prior_strength"] = params_.priorStrength;
    if (const auto own = params_.memberParams.find(name); own != params_.memberParams.end()) p.update(*own);
    SolverContext context;  // a member never gets the islands of the run around it
    context.store = entry.store != StoreUse::None ? store_ : nullptr;
    members.push_back({name, entry.make(p, context), {}, nullptr, false, {}});
  }

  SharedBest shared(termination, progress);
  if (start_)
    if (auto start = start_(); start && validate(problem, *start).valid())
      shared.offer("start", computeFigures(problem, *start), &*start);
  for (Member& m : members) m.solver->setIncumbentSource([&shared] { return shared.solution(); });
  // A member whose estimate from the team's size does not fit the time or memory left is
  // not started, rather than started and stopped: it would take a core and memory the
  // others use (EL's population at thousands of robots).
  const ResourceBudget budget = budgetOf(termination);
  for (Member& m : members)
    if (const auto why = m.solver->cannotFit(problem, budget)) m.skipped = *why;
  std::atomic<bool> stop{false};  // a member proved optimality, or failed
  {
    std::vector<std::jthread> threads;
    for (Member& m : members) {
      if (!m.skipped.empty()) continue;
      threads.emplace_back([&, mp = &m] {
        Termination t = termination.child();
        t.cancelOn(&stop);
        try {
          mp->result = mp->solver->solve(problem, t, [&](const ProgressEvent& e) {
            if (e.improved && e.best) shared.offer(mp->name, *e.best, e.solution);
          });
          if (!mp->result.figures.assigned.empty()) shared.offer(mp->name, mp->result.figures, &mp->result.solution);
          if (mp->result.status == SolveStatus::Optimal) stop.store(true);
        } catch (const std::bad_alloc&) {
          // Memory ran out: every member stops, and the portfolio returns what they found.
          mp->outOfMemory = true;
          stop.store(true);
        } catch (...) {
          mp->error = std::current_exception();
          stop.store(true);
        }
      });
    }
  }
  for (const Member& m : members)
    if (m.error) std::rethrow_exception(m.error);

  SolveResult best;
  best.figures = computeFigures(problem, best.solution);
  std::string from;
  nlohmann::json summary = nlohmann::json::object();
  bool anyOptimal = false, allInfeasible = !members.empty();
  for (Member& m : members) {
    const double first = m.result.stats.firstSolutionSeconds;
    summary[m.name] = {{"status", std::string(statusName(m.result.status))},
                       {"assigned", m.result.figures.assigned.size()},
                       {"cost", m.result.figures.cost},
                       {"first_solution_s", first >= 0 ? nlohmann::json(first) : nlohmann::json()}};
    if (m.outOfMemory) summary[m.name]["stopped_by"] = std::string(stopReasonName(StopReason::MemoryLimit));
    if (!m.skipped.empty()) {
      summary[m.name]["status"] = "skipped";
      summary[m.name]["skipped"] = m.skipped;
      best.stats.skipped.push_back(m.skipped);
    }
    for (const std::string& phase : m.result.stats.skipped) best.stats.skipped.push_back(phase);
    anyOptimal = anyOptimal || m.result.status == SolveStatus::Optimal;
    allInfeasible = allInfeasible && m.result.status == SolveStatus::Infeasible;
    if (!m.result.figures.assigned.empty() && (from.empty() || isBetter(m.result.figures, best.figures))) {
      best.solution = m.result.solution;
      best.figures = m.result.figures;
      from = m.name;
    }
  }
  // A member that ran out of memory has no result of its own: its best is the shared one.
  if (const auto sharedBest = shared.solution()) {
    const SolutionFigures& f = shared.solutionFigures();
    if (!f.assigned.empty() && (from.empty() || isBetter(f, best.figures))) {
      best.solution = *sharedBest;
      best.figures = f;
      from = shared.source();
    }
  }
  best.status = anyOptimal ? SolveStatus::Optimal
                           : (!from.empty() ? SolveStatus::Feasible
                                            : (allInfeasible ? SolveStatus::Infeasible : SolveStatus::Timeout));
  const nlohmann::json& log = shared.log();
  best.stats.elapsedSeconds = termination.elapsed();
  best.stats.iterations = members.size();
  best.stats.improvements = log.size();
  if (!log.empty()) {
    best.stats.firstSolutionSeconds = log.front()["t"].get<double>();
    best.stats.bestSolutionSeconds = log.back()["t"].get<double>();
  }
  best.stats.stoppedBy = termination.check(0).value_or(StopReason::Completed);
  if (std::any_of(members.begin(), members.end(), [](const Member& m) { return m.outOfMemory; }))
    best.stats.stoppedBy = StopReason::MemoryLimit;
  best.stats.extra = {{"best_from", from}, {"improvement_log", log}, {"members", summary}};
  best.stats.bestFrom = from;
  // A member's bound holds for every solution: the strongest on the best's robots gives the gap.
  for (const Member& m : members) {
    const auto& b = m.result.bound;
    if (!b || !b->costLower || b->assignedUpper != best.figures.assigned.size()) continue;
    if (!best.bound || *b->costLower > best.bound->costLower.value_or(0)) best.bound = b;
  }
  if (best.bound) {
    best.stats.extra["cost_lower_bound"] = *best.bound->costLower;
    best.stats.extra["gap"] = best.status == SolveStatus::Optimal ? 0.0 : relativeGap(best.figures, best.bound).value();
  }
  return best;
}

}  // namespace sbcorla
