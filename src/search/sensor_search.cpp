#include "sbcorla/search/sensor_search.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/search/incumbent.hpp"
#include "sbcorla/util/random.hpp"
#include "sensor_moves.hpp"

namespace sbcorla {

const ParamTable<SensorSearchParams>& sensorSearchParamTable() {
  static const ParamTable<SensorSearchParams> table = [] {
    ParamTable<SensorSearchParams> t("sensors");
    t.add("trials", SBCORLA_FIELD(caTrials), anyValue<std::uint64_t>(), "CA orderings per sensor set (0: none)");
    t.add("random_trials", SBCORLA_FIELD(raTrials), anyValue<std::uint64_t>(),
          "RA random orderings per sensor set (0: none)");
    t.add("seed", SBCORLA_FIELD(seed), anyValue<std::uint64_t>(),
          "seed of RA, of the order neighbours are tried in, and of the kicks");
    t.add("patience", SBCORLA_FIELD(patience), anyValue<std::uint64_t>(),
          "kicks in a row without a better solution before the search ends");
    t.addText("start", SBCORLA_FIELD(startFile),
              "a solution file whose sensors the search starts from (empty: CA's solution)");
    t.add("max_local_nodes", SBCORLA_FIELD(potential.maxLocalNodes), between(1, kMaxLocalNodes),
          "bound on a robot's own nodes per potential solution", "potential-solution size bound");
    t.rule([](const SensorSearchParams& p) {
      if (p.caTrials == 0 && p.raTrials == 0)
        throw std::invalid_argument("sensor search needs CA or RA trials per sensor set, got 0 and 0");
    });
    return t;
  }();
  return table;
}

void SensorSearchParams::validate() const { sensorSearchParamTable().check(*this); }

Problem withSensors(const Problem& problem, const std::vector<std::vector<SensorId>>& sensors) {
  const Team& from = problem.team;
  if (sensors.size() != from.robotCount())
    throw std::invalid_argument("sensors for " + std::to_string(sensors.size()) + " robots, the team has " +
                                std::to_string(from.robotCount()));
  Team team;
  team.setName(from.name());
  for (const Sensor& s : from.sensors()) team.addSensor(s);
  for (const InfoType& t : from.infoTypes()) team.addInfoType(t);
  for (const Schema& s : from.schemas()) team.addSchema(s);
  team.setLimits(from.limits());
  for (RobotId r = 0; r < from.robotCount(); ++r) {
    Robot robot = from.robot(r);
    std::vector<SensorId> kept = sensors[r];
    std::sort(kept.begin(), kept.end());
    kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
    for (SensorId s : kept)
      if (!std::binary_search(robot.sensors.begin(), robot.sensors.end(), s))
        throw std::invalid_argument("robot '" + robot.id + "' has no sensor " + std::to_string(s));
    robot.sensors = std::move(kept);
    robot.typeLabel.clear();  // a label would tie robots that now differ
    robot.type.clear();
    team.addRobot(std::move(robot));
  }
  return Problem{std::move(team), problem.task, problem.estimates};
}

std::string SensorSearchSolver::summary(const SolveResult& r) const {
  return fmt::format("first solution {}, best at {:.3f} s, {} sensor sets and {} kicks in {:.3f} s ({})",
                     firstSolutionText(r.stats), r.stats.bestSolutionSeconds, r.stats.iterations,
                     r.stats.extra.value("kicks", 0), r.stats.elapsedSeconds, stopReasonName(r.stats.stoppedBy));
}

SensorSearchSolver::SensorSearchSolver(SensorSearchParams params) : params_(std::move(params)) { params_.validate(); }

namespace {

/// The search's state: which (robot, sensor) pairs with a cost are on. Free sensors are
/// always on: leaving one out can only lose solutions. With `privateOn`, so are private
/// sensors, those whose schemas are all about their own robot (no partner, no link:
/// application A's gps), which serve only their owner's own items.
class SensorSets {
 public:
  SensorSets(const Team& team, bool privateOn) : team_(team), alwaysOn_(team.sensors().size(), 0) {
    for (SensorId s = 0; s < team.sensors().size(); ++s) alwaysOn_[s] = team.sensor(s).cost <= 0 || privateOn;
    if (privateOn)
      for (SchemaId s = 0; s < team.schemas().size(); ++s)
        if (team.schema(s).isCommunication() || team.isRelational(s, Role::None))
          for (SensorId sensor : team.schema(s).sensors) alwaysOn_[sensor] = team.sensor(sensor).cost <= 0;
    for (RobotId r = 0; r < team.robotCount(); ++r)
      for (SensorId s : team.robot(r).sensors)
        if (!alwaysOn_[s]) {
          index_.emplace(std::make_pair(r, s), keys_.size());
          keys_.emplace_back(r, s);
        }
  }
  [[nodiscard]] std::size_t size() const { return keys_.size(); }
  /// The sensor kind of each unit, in unit order.
  [[nodiscard]] std::vector<std::uint32_t> kinds() const {
    std::vector<std::uint32_t> out;
    out.reserve(keys_.size());
    for (const auto& key : keys_) out.push_back(key.second);
    return out;
  }

  [[nodiscard]] std::vector<char> usedBy(const TeamSolution& s) const {
    std::vector<char> on(keys_.size(), 0);
    for (const SchemaInstance& n : s.nodes)
      for (SensorId sensor : team_.schema(n.schema).sensors)
        if (const auto it = index_.find({n.robot, sensor}); it != index_.end()) on[it->second] = 1;
    return on;
  }

  [[nodiscard]] std::vector<std::vector<SensorId>> robotsSensors(const std::vector<char>& on) const {
    std::vector<std::vector<SensorId>> out(team_.robotCount());
    for (RobotId r = 0; r < team_.robotCount(); ++r)
      for (SensorId s : team_.robot(r).sensors)
        if (alwaysOn_[s]) out[r].push_back(s);
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (on[i]) out[keys_[i].first].push_back(keys_[i].second);
    return out;
  }

 private:
  const Team& team_;
  std::vector<char> alwaysOn_;  // by sensor kind
  std::vector<std::pair<RobotId, SensorId>> keys_;
  std::map<std::pair<RobotId, SensorId>, std::size_t> index_;
};

/// Two to four random sensors switched on or off.
std::vector<char> kick(std::vector<char> on, Rng& rng) {
  const std::size_t flips = 2 + rng.below(3);
  for (std::size_t i = 0; i < flips && !on.empty(); ++i) {
    const std::size_t u = rng.below(on.size());
    on[u] = static_cast<char>(!on[u]);
  }
  return on;
}

}  // namespace

SolveResult SensorSearchSolver::solve(const Problem& problem, const Termination& termination,
                                      const ProgressFn& progress) {
  Rng rng(params_.seed);
  Incumbent best(problem, termination, progress);
  std::uint64_t evaluations = 0;
  std::optional<StopReason> stop;
  // The inner searches stop with the outer clock and cancellation, not with its budget,
  // which counts sensor sets.
  const Termination inner = termination.child();

  const auto keepIfBest = [&](const SolveResult& found) {
    best.setIterations(evaluations);
    best.offer(found.solution, found.figures);
  };
  // CA's and RA's best on the team with only the sensors `on` of `sets` (every sensor
  // when null).
  const auto judge = [&](const SensorSets* sets, const std::vector<char>* on) {
    const Problem sub = on ? withSensors(problem, sets->robotsSensors(*on)) : problem;
    ++evaluations;
    std::optional<SolveResult> found;
    const auto take = [&](SolveResult r) {
      if (!r.figures.assigned.empty() && (!found || isBetter(r.figures, found->figures))) found = std::move(r);
    };
    if (params_.caTrials > 0) {
      CaParams ca;
      ca.trials = params_.caTrials;
      ca.potential = params_.potential;
      take(CaSolver(ca).solve(sub, inner));
    }
    if (params_.raTrials > 0 && !inner.shouldStop(0)) {
      RaParams ra;
      ra.trials = params_.raTrials;
      ra.seed = params_.seed * 0x9E3779B97F4A7C15ULL + evaluations;
      ra.potential = params_.potential;
      take(RaSolver(ra).solve(sub, inner));
    }
    if (found) keepIfBest(*found);
    return found;
  };

  SolveResult current;
  std::optional<TeamSolution> start = params_.start;
  if (!start && !params_.startFile.empty()) start = readStartSolution(problem, params_.startFile);
  if (start) {
    if (const auto report = validate(problem, *start); !report.valid())
      throw std::invalid_argument("the start solution is not valid: " + report.violations.front().message);
    current.solution = *start;
    current.figures = computeFigures(problem, current.solution);
    keepIfBest(current);
  } else if (auto found = judge(nullptr, nullptr)) {
    current = std::move(*found);
  }

  // Two phases: first with the private sensors always on (the search moves only sensors
  // that serve others, so a hub moves from a robot with gps to another in one swap:
  // application A at 25 robots, 105 for four seeds of five instead of 107-108.5), then
  // over every sensor with a cost from the best found (a robot without its private
  // sensors must take help, which CA would otherwise not give it: application D).
  std::uint64_t kicks = 0;
  const SensorSets movable(problem.team, true), all(problem.team, false);
  for (const SensorSets* sets : {&movable, &all}) {
    if (sets == &movable && movable.size() == all.size()) continue;  // no private sensor
    if (sets == &all) {
      current.solution = best.solution();
      current.figures = best.figures();
    }
    std::set<std::vector<char>> tried;
    const std::vector<std::uint32_t> kinds = sets->kinds();
    std::uint64_t fruitless = 0, phaseKicks = 0, improvementsAtKick = best.stats().improvements;
    while (!current.figures.assigned.empty() && !(stop = termination.check(evaluations))) {
      // Local search: the first better neighbour of the current solution's sensors, until none.
      for (bool moved = true; moved && !stop;) {
        moved = false;
        const std::vector<char> on = sets->usedBy(current.solution);
        tried.insert(on);
        detail::SensorMoves moves(on, kinds, rng);
        while (const auto next = moves.next()) {
          if ((stop = termination.check(evaluations))) break;
          if (!tried.insert(*next).second) continue;
          if (auto found = judge(sets, &*next); found && isBetter(found->figures, current.figures)) {
            current = std::move(*found);
            moved = true;
            break;
          }
        }
      }
      if (stop) break;
      // A local optimum: kick the best's sensors (a few random flips) and search from
      // there, until `patience` kicks in a row found nothing better.
      fruitless = best.stats().improvements > improvementsAtKick ? 0 : fruitless + (phaseKicks > 0 ? 1 : 0);
      if (fruitless >= params_.patience) break;
      improvementsAtKick = best.stats().improvements;
      ++phaseKicks;
      const std::vector<char> kicked = kick(sets->usedBy(best.solution()), rng);
      if (!tried.insert(kicked).second) continue;
      if (auto found = judge(sets, &kicked)) current = std::move(*found);
    }
    kicks += phaseKicks;
    if (stop) break;
  }
  best.setIterations(evaluations);
  SolveResult result = best.result(SolveStatus::Timeout, stop.value_or(StopReason::Completed));
  result.stats.extra["sensor_sets"] = evaluations;
  result.stats.extra["sensors_with_cost"] = all.size();
  result.stats.extra["kicks"] = kicks;
  result.stats.extra["seed"] = params_.seed;
  return result;
}

}  // namespace sbcorla
