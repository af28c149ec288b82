#include "sbcorla/portfolio/warm_started_exact.hpp"

#include <optional>
#include <stdexcept>

#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/search/incumbent.hpp"
#include "sbcorla/search/sensor_search.hpp"

namespace sbcorla {

namespace {
/// The share of the time left that the sensor search gets after an exact run that ended
/// early (the rest stays for writing the answer).
constexpr double kLeftoverShare = 0.9;
}  // namespace

const ParamTable<WarmStartParams>& warmStartParamTable() {
  static const ParamTable<WarmStartParams> table = [] {
    ParamTable<WarmStartParams> t("exact");
    t.embed(exactParamTable(), SBCORLA_FIELD(exact));
    t.add("warm_start_trials", SBCORLA_FIELD(warmStartTrials), anyValue<std::uint64_t>(),
          "CA orderings for the first incumbent when no start is given (0: no CA)");
    t.add("warm_start_random_trials", SBCORLA_FIELD(warmStartRandomTrials), anyValue<std::uint64_t>(),
          "RA orderings when CA serves fewer than every robot (0: no RA)");
    t.add("warm_start_share", SBCORLA_FIELD(warmStartShare), between(0.0, 1.0),
          "of the time left, the most CA and RA may take together", "warm start share");
    t.add("seed", SBCORLA_FIELD(seed), anyValue<std::uint64_t>(), "seed of RA and of the sensor search");
    t.add("sensor_search_trials", SBCORLA_FIELD(sensorSearchTrials), anyValue<std::uint64_t>(),
          "CA and RA orderings per sensor set of the sensor search that improves the start (0: no sensor search)");
    t.add("sensor_search_share", SBCORLA_FIELD(sensorSearchShare), between(0.0, 1.0),
          "of the time left, the most the sensor search may take before the exact solver", "sensor search share");
    return t;
  }();
  return table;
}

void WarmStartParams::validate() const { warmStartParamTable().check(*this); }

WarmStartedExactSolver::WarmStartedExactSolver(WarmStartParams params) : params_(std::move(params)) {
  params_.validate();
}

SolveResult WarmStartedExactSolver::solve(const Problem& problem, const Termination& termination,
                                          const ProgressFn& progress) {
  if (external_) {
    ExactSolver exact(params_.exact);
    exact.setIncumbentSource(external_);
    return exact.solve(problem, termination, progress);
  }
  const std::size_t n = problem.team.robotCount();
  Incumbent best(problem, termination, progress);
  const auto take = [&](const SolveResult& r) { best.offer(r.solution, r.figures); };

  std::optional<TeamSolution> start = params_.exact.start;
  if (!start && !params_.exact.startFile.empty()) start = readStartSolution(problem, params_.exact.startFile);
  if (start) {
    if (const auto report = validate(problem, *start); !report.valid())
      throw std::invalid_argument("the start solution is not valid: " + report.violations.front().message);
    best.offer(*start);
  } else {
    const Termination warm = termination.child(params_.warmStartShare);
    if (params_.warmStartTrials > 0) {
      CaParams ca;
      ca.trials = params_.warmStartTrials;
      const SolveResult first = CaSolver(ca).solve(problem, warm);
      take(first);
      // At thousands of robots one ordering can take longer than the share (A at 10,000:
      // half a second): CA's first ordering then gets the time it needs, for everything
      // after builds on a complete start.
      if (first.figures.assigned.size() < n && first.stats.iterations <= 1 &&
          first.stats.stoppedBy == StopReason::TimeLimit && !termination.shouldStop(0)) {
        ca.trials = 1;
        take(CaSolver(ca).solve(problem, termination));
      }
    }
    if (params_.warmStartRandomTrials > 0 && best.figures().assigned.size() < n) {
      RaParams ra;
      ra.trials = params_.warmStartRandomTrials;
      ra.seed = params_.seed;
      take(RaSolver(ra).solve(problem, warm));
    }
  }
  // The sensor-set local search from there: on application A at 15 robots it finds 63.5 in
  // under a second, where CA's orderings give 67 (docs/exact.md).
  std::uint64_t sensorSets = 0;
  const auto searchSensors = [&](double share) {
    if (!best.has() || params_.sensorSearchTrials == 0 || termination.shouldStop(0)) return;
    SensorSearchParams search;
    search.caTrials = search.raTrials = params_.sensorSearchTrials;
    search.seed = params_.seed + sensorSets;
    search.start = best.solution();
    const SolveResult found = SensorSearchSolver(search).solve(problem, termination.child(share));
    sensorSets += found.stats.iterations;
    take(found);
  };
  searchSensors(params_.sensorSearchShare);

  ExactParams exactParams = params_.exact;
  exactParams.start.reset();
  exactParams.startFile.clear();
  ExactSolver exact(exactParams);
  exact.setIncumbentSource([&]() -> std::optional<TeamSolution> {
    if (!best.has()) return std::nullopt;
    return best.solution();
  });
  const SolveResult proved = exact.solve(problem, termination, [&](const ProgressEvent& e) {
    if (e.improved && e.solution && e.best) best.offer(*e.solution, *e.best);
  });
  take(proved);
  // An exact run that ended early and short of the gap (its flows not all enumerated, so
  // nothing to prove) leaves its time to the sensor search.
  const std::optional<double> gap = relativeGap(best.figures(), proved.bound);
  if (proved.status != SolveStatus::Optimal && proved.status != SolveStatus::Infeasible &&
      !(gap && *gap <= params_.exact.gap))
    searchSensors(kLeftoverShare);

  const SolveStatus none = proved.status == SolveStatus::Infeasible ? SolveStatus::Infeasible : SolveStatus::Timeout;
  SolveResult result = best.result(none, termination.check(0).value_or(StopReason::Completed));
  if (proved.status == SolveStatus::Optimal && compareSolutions(result.figures, proved.figures) == 0)
    result.status = SolveStatus::Optimal;
  result.bound = proved.bound;
  result.stats.iterations = proved.stats.iterations;
  result.stats.extra = proved.stats.extra;
  result.stats.skipped = proved.stats.skipped;
  result.stats.extra["sensor_sets"] = sensorSets;
  result.stats.extra["gap"] =
      result.status == SolveStatus::Optimal ? 0.0 : relativeGap(result.figures, proved.bound).value_or(1.0);
  return result;
}

}  // namespace sbcorla
