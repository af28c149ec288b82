#include "sbcorla/exact/exact_solver.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "charged_bound.hpp"
#include "cost_unit.hpp"
#include "flow_model.hpp"
#include "flow_rounding.hpp"
#include "lagrangian_bound.hpp"
#include "milp.hpp"
#include "restricted_flows.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/search/sensor_search.hpp"

namespace sbcorla {

void ExactParams::validate() const {
  if (!(gap >= 0 && gap < 1)) throw std::invalid_argument(fmt::format("gap must be in [0, 1), got {}", gap));
  if (!(warmStartShare >= 0 && warmStartShare <= 1))
    throw std::invalid_argument(fmt::format("warm start share must be in [0, 1], got {}", warmStartShare));
  if (!(enumerationShare > 0 && enumerationShare <= 1))
    throw std::invalid_argument(fmt::format("enumeration share must be in (0, 1], got {}", enumerationShare));
  if (limits.perDemand < 1 || limits.total < 1) throw std::invalid_argument("flow limits must be >= 1");
  if (!(lagrangianShare >= 0 && lagrangianShare <= 1))
    throw std::invalid_argument(fmt::format("lagrangian share must be in [0, 1], got {}", lagrangianShare));
  if (!(restrictedShare >= 0 && restrictedShare <= 1))
    throw std::invalid_argument(fmt::format("restricted share must be in [0, 1], got {}", restrictedShare));
  if (restrictedFlows < 1) throw std::invalid_argument("restricted flows must be >= 1, got 0");
  if (!(sensorSearchShare >= 0 && sensorSearchShare <= 1))
    throw std::invalid_argument(fmt::format("sensor search share must be in [0, 1], got {}", sensorSearchShare));
}

ExactSolver::ExactSolver(ExactParams params) : params_(std::move(params)) { params_.validate(); }

double completeCostLowerBound(const Problem& problem) {
  const Team& team = problem.team;
  double bound = 0;
  for (RobotId r = 0; r < team.robotCount(); ++r)
    for (TypeId k : problem.task.required) {
      double cheapest = std::numeric_limits<double>::infinity();
      for (SchemaId s : team.schemasOf(r)) {
        const Schema& schema = team.schema(s);
        if (schema.isCommunication() ? schema.receive == k : schema.output == k) cheapest = std::min(cheapest, schema.cost);
      }
      bound += cheapest;
    }
  return bound;
}

namespace {

/// What is known about the best solution once the search ends.
struct Bounds {
  std::size_t assignedUpper = 0;           ///< no solution serves more robots
  std::optional<double> costLower;         ///< at the incumbent's number of robots
};

/// Turns a lower bound on the stage-1 objective (cost - w * assigned) into bounds on
/// robots and cost: a solution serving a robots has objective in [-w a, -w a + w).
Bounds fromObjectiveBound(double objectiveBound, double w, std::size_t assigned, std::size_t robots) {
  Bounds b;
  const double upper = std::floor((w - objectiveBound) / w - 1e-9);
  b.assignedUpper = static_cast<std::size_t>(std::clamp(upper, 0.0, static_cast<double>(robots)));
  if (b.assignedUpper <= assigned) {
    b.assignedUpper = assigned;
    b.costLower = std::max(0.0, objectiveBound + w * static_cast<double>(assigned));
  }
  return b;
}

/// Flow nodes (nonzeros of the linking rows, roughly) above which an incomplete flow set
/// is not modelled.
constexpr std::size_t kIncompleteModelNodes = 1000000;

/// Model nonzeros above which Clp's root LP takes longer than a minute here (measured:
/// application A at 10 robots, 150,000 nonzeros, 28-42 s; at 15 robots, 1.3 million,
/// unfinished after 40 s).
constexpr std::size_t kLpOutOfReach = 400000;

}  // namespace

SolveResult ExactSolver::solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) {
  using detail::FlowModel;
  using detail::MilpOptions;
  const std::size_t n = problem.team.robotCount();
  SolveResult result;
  result.figures = computeFigures(problem, result.solution);
  std::uint64_t step = 0;
  const auto offer = [&](TeamSolution candidate) {
    const SolutionFigures f = computeFigures(problem, candidate);
    if (!isBetter(f, result.figures)) return false;
    result.solution = std::move(candidate);
    result.figures = f;
    result.stats.bestSolutionSeconds = termination.elapsed();
    if (result.stats.firstSolutionSeconds < 0) result.stats.firstSolutionSeconds = result.stats.bestSolutionSeconds;
    ++result.stats.improvements;
    if (progress) progress({termination.elapsed(), step, true, &result.figures, {}, &result.solution});
    return true;
  };
  const double unit = detail::costUnit(problem.team);
  std::optional<TeamSolution> start = params_.start;
  if (!params_.startFile.empty())
    start = readStartSolution(problem, params_.startFile);
  Termination warmStop = termination;
  if (const auto left = termination.remainingSeconds())
    warmStop.timeLimit(termination.elapsed() + params_.warmStartShare * *left);
  if (!start && params_.warmStartTrials > 0) {
    CaParams warm;
    warm.trials = params_.warmStartTrials;
    SolveResult ca = CaSolver(warm).solve(problem, warmStop);
    if (!ca.figures.assigned.empty()) start = std::move(ca.solution);
  }
  const std::optional<SolutionFigures> startFigures =
      start ? std::optional(computeFigures(problem, *start)) : std::nullopt;
  if (!params_.start && params_.startFile.empty() && params_.warmStartRandomTrials > 0 &&
      (!startFigures || startFigures->assigned.size() < n)) {
    RaParams warm;
    warm.trials = params_.warmStartRandomTrials;
    warm.seed = params_.seed;
    SolveResult ra = RaSolver(warm).solve(problem, warmStop);
    if (!ra.figures.assigned.empty() && (!startFigures || isBetter(ra.figures, *startFigures)))
      start = std::move(ra.solution);
  }
  if (start) {
    if (const auto report = validate(problem, *start); !report.valid())
      throw std::invalid_argument("the start solution is not valid: " + report.violations.front().message);
    offer(*start);
  }
  // The sensor-set local search from there: on application A at 15 robots it finds 63.5 in
  // under a second, where CA's orderings give 67 and the MILP had 66 after 60 s.
  std::uint64_t sensorSets = 0;
  const auto searchSensors = [&](double share) {
    if (!start || params_.sensorSearchTrials == 0 || termination.shouldStop(0)) return;
    Termination sensorStop = termination;
    if (const auto left = termination.remainingSeconds()) sensorStop.timeLimit(termination.elapsed() + share * *left);
    SensorSearchParams search;
    search.caTrials = search.raTrials = params_.sensorSearchTrials;
    search.seed = params_.seed + sensorSets;
    search.start = result.figures.assigned.empty() ? *start : result.solution;
    SolveResult found = SensorSearchSolver(search).solve(problem, sensorStop);
    sensorSets += found.stats.iterations;
    if (!found.figures.assigned.empty() && offer(found.solution)) start = std::move(found.solution);
  };
  searchSensors(params_.sensorSearchShare);

  // ---- flows, within their share of the time ------------------------------------------
  Termination enumerationStop = termination;
  if (const auto left = termination.remainingSeconds())
    enumerationStop.timeLimit(termination.elapsed() + params_.enumerationShare * *left);
  FlowSet fs = enumerateFlows(problem, params_.limits, &enumerationStop);
  const double enumerated = termination.elapsed();
  // No time for a model of them, or an incomplete set (no proof) too large for CBC to
  // search within a budget (B at 10 robots: a million columns): only the starts' flows.
  std::size_t flowNodes = 0;
  for (const auto& perRobot : fs.flows)
    for (const auto& perType : perRobot)
      for (const Flow& f : perType) flowNodes += f.placed.size();
  if (termination.shouldStop(0) || (!fs.complete && flowNodes > kIncompleteModelNodes)) {
    for (auto& perRobot : fs.flows)
      for (auto& perType : perRobot) perType.clear();
    fs.complete = false;
  }
  // The charged bound (charged_bound.hpp) on complete solutions: where the flows are not
  // all enumerated the model bounds nothing (B at 10 robots: 70 where the structural bound
  // is 15), and where they are it is there before the model's (B at 5 robots: 35, where
  // the Lagrangian bound had 12 after 10 s). It takes 0.01-0.3 s (A at 25 robots: 1.3 s).
  std::optional<double> charged;
  if (!termination.shouldStop(0))
    if (const double b = detail::chargedCostLowerBound(problem, &termination).cost; std::isfinite(b)) charged = b;
  // Without every flow nothing can be proven, and the model of the starts' flows is solved
  // at once: the rest of the time goes to the sensor search (B from 10 robots).
  if (!fs.complete) searchSensors(0.9);
  std::vector<TeamSolution> starts;
  if (start) starts.push_back(*start);
  if (incumbent_)
    if (auto s = incumbent_(); s && validate(problem, *s).valid()) {
      starts.push_back(*s);
      offer(std::move(*s));
    }
  std::vector<std::vector<std::vector<int>>> startFlows;
  for (const TeamSolution& s : starts) startFlows.push_back(addSolutionFlows(fs, problem, s));

  auto model = std::make_unique<const FlowModel>(problem, fs);

  // ---- a Lagrangian bound, and the flows it proves useless -----------------------------
  // Only for complete flows and a complete incumbent: then the optimum serves every robot
  // too, so the bound on complete solutions (the assigned columns fixed at 1) is a bound.
  std::optional<double> lagrangian;      // on the stage-1 objective, rounded up to the cost unit
  std::optional<double> lagrangianCost;  // the bound itself, on the cost of complete solutions
  std::size_t flowsFixed = 0;
  int lagrangianIterations = 0;
  detail::RestrictedRuns restricted;
  if (fs.complete && params_.lagrangianShare > 0 && params_.lagrangianIterations > 0 &&
      result.figures.assigned.size() == n && !termination.shouldStop(0)) {
    ++step;
    const auto incumbentObjective = [&] { return result.figures.cost - model->weight() * static_cast<double>(n); };
    // Above kLpOutOfReach nonzeros the root LP does not finish within a minute, so CBC
    // would add nothing: the Lagrangian bound gets nearly all the time there, and the
    // restricted models the rest.
    const bool outOfReach = model->milp().nonzeros() > kLpOutOfReach;
    Termination lagrangianStop = termination;
    if (const auto left = termination.remainingSeconds())
      lagrangianStop.timeLimit(termination.elapsed() +
                               (outOfReach ? std::max(params_.lagrangianShare, 0.9) : params_.lagrangianShare) * *left);
    detail::LagrangianOptions options;
    options.convexityRows = model->demandRows();
    options.fixedOne.assign(model->milp().objective.size(), 0);
    for (int c : model->assignedColumns()) options.fixedOne[static_cast<std::size_t>(c)] = 1;
    options.upperBound = incumbentObjective();
    options.maxIterations = static_cast<int>(std::min<std::uint64_t>(params_.lagrangianIterations, 1u << 30));
    options.stop = &lagrangianStop;
    options.initial = model->fairShares();
    // Every cost is a multiple of the unit, so a bound above the incumbent's objective less
    // a unit proves it.
    if (unit > 0) options.stopAt = incumbentObjective() - unit + 1e-6 * unit;
    const detail::LagrangianResult lag = detail::lagrangianBound(model->milp(), options);
    lagrangianIterations = lag.iterations;
    if (lag.found) {
      const double complete = model->weight() * static_cast<double>(n);
      lagrangianCost = lag.bound + complete;
      lagrangian = detail::roundUpToUnit(*lagrangianCost, unit) - complete;
      // The averaged choices, rounded, may beat the incumbent (and sharpen the fixing below).
      for (const auto mode : {detail::Rounding::MostTrusted, detail::Rounding::CheapestMargin})
        if (const auto cols = model->columnsOf(detail::roundFlows(problem, fs, *model, lag.primal, lag.penalty, mode))) {
          TeamSolution rounded = model->extract(cols->first);
          if (validate(problem, rounded).valid() && offer(rounded)) starts.push_back(std::move(rounded));
        }
      // So may the MILP over the flows of least reduced cost (restricted_flows.hpp).
      if (params_.restrictedShare > 0 && !termination.shouldStop(0) && *lagrangian < incumbentObjective() - 1e-9) {
        ++step;
        Termination restrictedStop = termination;
        if (const auto left = termination.remainingSeconds())
          restrictedStop.timeLimit(termination.elapsed() + (outOfReach ? 0.95 : params_.restrictedShare) * *left);
        restricted = detail::solveRestricted(problem, fs, *model, lag.penalty, params_.restrictedFlows, result.solution,
                                             restrictedStop, [&](const TeamSolution& s) { return offer(s); });
        if (restricted.improved) starts.push_back(result.solution);
      }
    }
    // A smaller model is of use only to CBC, which needs time for it (see below).
    const auto left = termination.remainingSeconds();
    if (lag.found && (!left || *left > 2e-6 * static_cast<double>(model->milp().nonzeros()))) {
      const bool improved = starts.size() > startFlows.size();  // a start found above
      // A flow whose penalties (its own, its nodes', sensors', links'...) lift the bound
      // above the incumbent is in no solution as good: it leaves the model.
      const double limit = incumbentObjective() + 1e-7 * std::max(1.0, std::abs(incumbentObjective()));
      for (RobotId r = 0; r < n; ++r)
        for (std::size_t k = 0; k < fs.flows[r].size(); ++k) {
          std::vector<Flow> kept;
          for (std::size_t f = 0; f < fs.flows[r][k].size(); ++f) {
            double penalty = 0;
            for (int c : model->forcedColumns(r, k, f)) penalty += lag.penalty[static_cast<std::size_t>(c)];
            if (lag.bound + penalty <= limit) kept.push_back(std::move(fs.flows[r][k][f]));
          }
          flowsFixed += fs.flows[r][k].size() - kept.size();
          fs.flows[r][k] = std::move(kept);
        }
      if (flowsFixed > 0 || improved) {
        startFlows.clear();
        for (const TeamSolution& s : starts) startFlows.push_back(addSolutionFlows(fs, problem, s));
        model = std::make_unique<const FlowModel>(problem, fs);
      }
    }
  }

  // ---- stage 1: robots and cost --------------------------------------------------------
  std::optional<double> cutoff;
  for (const auto& chosen : startFlows)
    if (const auto cols = model->columnsOf(chosen)) cutoff = std::min(cutoff.value_or(cols->second), cols->second);
  const auto secondsLeft = [&] { return termination.remainingSeconds().value_or(1e7); };
  // The gap is relative to the cost; CBC's objective carries -w per robot, so it gets the
  // gap as an absolute one on a cost it cannot beat (the start's, or a lower bound).
  double referenceCost = result.figures.assigned.size() == n ? result.figures.cost : completeCostLowerBound(problem);
  if (!std::isfinite(referenceCost)) referenceCost = 0;
  MilpOptions stage1{secondsLeft(), params_.gap * referenceCost, {}, &termination};
  if (cutoff) stage1.cutoff = *cutoff - 1e-7 * std::max(1.0, std::abs(*cutoff));
  ++step;
  // Loading a model into CBC and starting its root cannot be interrupted: about 2 µs per
  // nonzero (measured: B-5's 6 million nonzeros took 11 s with 0.3 s left), so a run
  // without that much time left does not start it.
  const auto left = termination.remainingSeconds();
  detail::MilpResult costly;
  costly.bound = -std::numeric_limits<double>::infinity();
  const double startObjective =
      result.figures.cost - model->weight() * static_cast<double>(result.figures.assigned.size());
  if (lagrangian && *lagrangian >= startObjective - 1e-9 * std::max(1.0, std::abs(startObjective))) {
    costly.proven = true;  // the bound meets the incumbent: nothing is better, CBC is not needed
    costly.bound = startObjective;
  } else if (lagrangian && params_.gap > 0 && *lagrangian >= startObjective - stage1.absoluteGap) {
    // within the gap asked for: CBC is not needed either
  } else if (!left || *left > 2e-6 * static_cast<double>(model->milp().nonzeros())) {
    costly = solveMilp(model->milp(), stage1);
  }
  if (lagrangian) costly.bound = std::max(costly.bound, *lagrangian);
  if (costly.found()) offer(model->extract(costly.values));
  const double incumbentObjective =
      result.figures.cost - model->weight() * static_cast<double>(result.figures.assigned.size());
  bool proven = costly.proven && fs.complete;

  // ---- stage 2: success probability at that cost ---------------------------------------
  bool probabilityProven = false;
  if (proven && !result.figures.assigned.empty() && !termination.shouldStop(0)) {
    ++step;
    const detail::MilpResult likely = solveMilp(model->probabilityStage(result.figures.assigned.size(), result.figures.cost),
                                                {secondsLeft(), 0, {}, &termination});
    if (likely.found()) offer(model->extract(likely.values));
    probabilityProven = likely.proven;
  }

  // ---- what is proven ------------------------------------------------------------------
  const std::size_t assigned = result.figures.assigned.size();
  Bounds bounds;
  bounds.assignedUpper = n;
  if (fs.complete) {
    const double objectiveBound =
        proven && params_.gap == 0 ? incumbentObjective : std::min(costly.bound, incumbentObjective);
    bounds = fromObjectiveBound(objectiveBound, model->weight(), assigned, n);
  }
  if (assigned == n && bounds.assignedUpper == n) {  // every robot served: the structural bound holds too
    bounds.costLower = std::max(bounds.costLower.value_or(0.0), completeCostLowerBound(problem));
    if (charged) bounds.costLower = std::max(*bounds.costLower, *charged);
  }
  if (bounds.costLower) bounds.costLower = detail::roundUpToUnit(*bounds.costLower, unit);
  double gap = 1;
  if (bounds.costLower && bounds.assignedUpper == assigned)
    gap = result.figures.cost > 0 ? std::max(0.0, (result.figures.cost - *bounds.costLower) / result.figures.cost) : 0.0;
  const bool optimal = proven && (assigned == 0 || probabilityProven) && gap <= 1e-9;
  if (optimal) gap = 0;

  if (optimal)
    result.status = assigned == 0 ? SolveStatus::Infeasible : SolveStatus::Optimal;
  else
    result.status = assigned > 0 ? SolveStatus::Feasible : SolveStatus::Timeout;
  result.stats.elapsedSeconds = termination.elapsed();
  result.stats.iterations = step;
  result.stats.stoppedBy = termination.check(0).value_or(StopReason::Completed);
  const auto& m = model->milp();
  result.stats.extra = {{"proven_optimal", optimal},
                        {"enumeration_complete", fs.complete},
                        {"enumeration_s", enumerated},
                        {"instances", fs.instances.size()},
                        {"placed_nodes", fs.placed.size()},
                        {"flows", model->flowCount()},
                        {"columns", m.objective.size()},
                        {"rows", m.rows.size()},
                        {"nonzeros", m.nonzeros()},
                        {"starts", starts.size()},
                        {"assigned_upper_bound", bounds.assignedUpper},
                        {"cost_lower_bound", bounds.costLower ? nlohmann::json(*bounds.costLower) : nlohmann::json()},
                        {"gap", gap},
                        {"lagrangian_iterations", lagrangianIterations},
                        {"flows_fixed", flowsFixed},
                        {"restricted_models", restricted.models},
                        {"sensor_sets", sensorSets},
                        {"restricted_flows_per_demand", restricted.largestPerDemand}};
  if (lagrangianCost) result.stats.extra["lagrangian_cost_bound"] = *lagrangianCost;
  if (charged) result.stats.extra["charged_cost_bound"] = *charged;
  // The root LP's bound on the cost of serving every robot (what the relaxation gives).
  if (fs.complete && std::isfinite(costly.rootBound))
    result.stats.extra["root_lp_cost_bound"] = costly.rootBound + model->weight() * static_cast<double>(n);
  return result;
}

}  // namespace sbcorla
