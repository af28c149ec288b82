#include "sbcorla/search/hybrid.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "sbcorla/exact/exact_solver.hpp"
#include "sbcorla/search/registry.hpp"

namespace sbcorla {

void HybridParams::validate() const {
  if (members.empty()) throw std::invalid_argument("hybrid: at least one member is needed");
  if (!(gap >= 0 && gap < 1)) throw std::invalid_argument("hybrid: gap must be in [0, 1), got " + std::to_string(gap));
  for (const std::string& m : members) {
    if (m == "hybrid") throw std::invalid_argument("hybrid: cannot be its own member");
    bool known = false;
    for (const SolverEntry& e : solverRegistry()) known = known || e.name == m;
    if (!known) throw std::invalid_argument("hybrid: unknown member '" + m + "'");
  }
}

HybridSolver::HybridSolver(HybridParams params) : params_(std::move(params)) { params_.validate(); }

SolveResult HybridSolver::solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) {
  struct Member {
    std::string name;
    std::unique_ptr<Solver> solver;
    SolveResult result;
    std::exception_ptr error;
  };
  std::vector<Member> members;
  for (const std::string& name : params_.members) {
    nlohmann::json p = nlohmann::json::object();
    if (name == "eca" || name == "era") {
      if (params_.repository.empty() || !std::filesystem::exists(params_.repository)) continue;
      p["repo"] = params_.repository;
    }
    if (name == "ra" || name == "era" || name == "sensors") p["seed"] = params_.seed;
    if (name == "el") {
      p["seed"] = params_.seed;
      p["threads"] = 1;  // the portfolio's threads are the parallelism
      p["stop_when_complete"] = false;
    }
    if (name == "exact") {
      if (params_.gap > 0) p["gap"] = params_.gap;
      p["seed"] = params_.seed;
      if (!params_.startFile.empty()) p["start"] = params_.startFile;
      // The sensors member does that search for everyone (its best reaches the exact one).
      if (std::find(params_.members.begin(), params_.members.end(), "sensors") != params_.members.end())
        p["sensor_search_trials"] = 0;
    }
    members.push_back({name, makeSolver(name, p), {}, nullptr});
  }

  std::atomic<bool> stop{false};
  std::atomic<int> running{static_cast<int>(members.size())};
  std::mutex mutex;
  SolutionFigures bestFigures;
  TeamSolution bestSolution;  // the members' best so far, for the exact member's cutoff
  bool haveBest = false;
  nlohmann::json log = nlohmann::json::array();
  const auto report = [&](const std::string& source, const ProgressEvent& e) {
    if (!e.best) return;
    const std::lock_guard lock(mutex);
    if (haveBest && !isBetter(*e.best, bestFigures)) return;
    bestFigures = *e.best;
    if (e.solution) bestSolution = *e.solution;
    haveBest = true;
    const double t = termination.elapsed();
    log.push_back({{"t", t}, {"source", source}, {"assigned", e.best->assigned.size()}, {"cost", e.best->cost}});
    if (progress) progress({t, e.iterations, true, &bestFigures, source});
  };
  for (Member& m : members)
    if (auto* exact = dynamic_cast<ExactSolver*>(m.solver.get()))
      exact->setIncumbentSource([&]() -> std::optional<TeamSolution> {
        const std::lock_guard lock(mutex);
        if (!haveBest || bestSolution.empty()) return std::nullopt;
        return bestSolution;
      });
  {
    std::vector<std::jthread> threads;
    for (Member& m : members) {
      threads.emplace_back([&, mp = &m] {
        Termination t;
        if (const auto left = termination.remainingSeconds()) t.timeLimit(*left);
        t.cancelOn(&stop);
        try {
          mp->result = mp->solver->solve(problem, t, [&](const ProgressEvent& e) {
            if (e.improved) report(mp->name, e);
          });
          if (!mp->result.figures.assigned.empty()) {
            ProgressEvent done;
            done.elapsedSeconds = t.elapsed();
            done.improved = true;
            done.best = &mp->result.figures;
            done.solution = &mp->result.solution;
            report(mp->name, done);
          }
          if (mp->result.status == SolveStatus::Optimal) stop.store(true);
        } catch (...) {
          mp->error = std::current_exception();
          stop.store(true);
        }
        running.fetch_sub(1);
      });
    }
    // Watch the outer termination (time limit, Ctrl-C) for the members.
    while (running.load() > 0) {
      if (termination.shouldStop(0)) stop.store(true);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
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
    summary[m.name] = {{"status", std::string(statusName(m.result.status))},
                       {"assigned", m.result.figures.assigned.size()},
                       {"cost", m.result.figures.cost},
                       {"first_solution_s", m.result.stats.firstSolutionSeconds}};
    anyOptimal = anyOptimal || m.result.status == SolveStatus::Optimal;
    allInfeasible = allInfeasible && m.result.status == SolveStatus::Infeasible;
    if (!m.result.figures.assigned.empty() && (from.empty() || isBetter(m.result.figures, best.figures))) {
      best.solution = m.result.solution;
      best.figures = m.result.figures;
      from = m.name;
    }
  }
  best.status = anyOptimal ? SolveStatus::Optimal
                           : (!from.empty() ? SolveStatus::Feasible
                                            : (allInfeasible ? SolveStatus::Infeasible : SolveStatus::Timeout));
  best.stats.elapsedSeconds = termination.elapsed();
  best.stats.iterations = members.size();
  best.stats.improvements = log.size();
  if (!log.empty()) {
    best.stats.firstSolutionSeconds = log.front()["t"].get<double>();
    best.stats.bestSolutionSeconds = log.back()["t"].get<double>();
  }
  best.stats.stoppedBy = termination.check(0).value_or(StopReason::Completed);
  best.stats.extra = {{"best_from", from}, {"improvement_log", log}, {"members", summary}};
  // The exact member's bound holds for every solution: with the best's robots, it gives the gap.
  for (const Member& m : members) {
    const nlohmann::json& x = m.result.stats.extra;
    if (m.name != "exact" || !x.contains("cost_lower_bound") || !x["cost_lower_bound"].is_number() ||
        x.value("assigned_upper_bound", std::size_t{0}) != best.figures.assigned.size())
      continue;
    const double lower = x["cost_lower_bound"].get<double>();
    best.stats.extra["cost_lower_bound"] = lower;
    best.stats.extra["gap"] = best.status == SolveStatus::Optimal || best.figures.cost <= 0
                                  ? 0.0
                                  : std::max(0.0, (best.figures.cost - lower) / best.figures.cost);
  }
  return best;
}

}  // namespace sbcorla
