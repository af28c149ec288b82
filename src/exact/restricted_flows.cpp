#include "restricted_flows.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "sbcorla/model/validator.hpp"

namespace sbcorla::detail {

FlowSet restrictFlows(const FlowSet& flows, const FlowModel& model, const std::vector<double>& penalty,
                      std::size_t perDemand, const Termination* stop) {
  struct Ranked {
    double reduced;
    RobotId robot;
    std::size_t type, flow;
  };
  // Ranked over all demands at once: a demand whose best flow is clearly best keeps few,
  // one with many flows near its best keeps many (on A-10 the optimum's flows rank 0 for
  // self-localised robots and 17-26 for the helped ones).
  std::vector<Ranked> ranked;
  std::size_t demands = 0;
  FlowSet kept;
  kept.instances = flows.instances;
  kept.placed = flows.placed;
  kept.combinations = flows.combinations;
  kept.flows.resize(flows.flows.size());
  std::vector<std::vector<std::vector<char>>> keep(flows.flows.size());
  for (RobotId r = 0; r < flows.flows.size(); ++r) {
    if (stop && stop->shouldStop(0)) {
      kept.complete = false;
      return kept;
    }
    kept.flows[r].resize(flows.flows[r].size());
    keep[r].resize(flows.flows[r].size());
    for (std::size_t k = 0; k < flows.flows[r].size(); ++k) {
      const auto& all = flows.flows[r][k];
      keep[r][k].assign(all.size(), 0);
      if (all.empty()) continue;
      ++demands;
      std::size_t best = ranked.size();
      for (std::size_t f = 0; f < all.size(); ++f) {
        double reduced = 0;
        for (int c : model.forcedColumns(r, k, f)) reduced += penalty[static_cast<std::size_t>(c)];
        ranked.push_back({reduced, r, k, f});
        if (reduced < ranked[best].reduced) best = ranked.size() - 1;
      }
      keep[r][k][ranked[best].flow] = 1;  // every demand keeps its best flow
    }
  }
  const std::size_t take = std::min(ranked.size(), perDemand * demands);
  const auto before = [](const Ranked& a, const Ranked& b) {
    return std::tie(a.reduced, a.robot, a.type, a.flow) < std::tie(b.reduced, b.robot, b.type, b.flow);
  };
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(take), ranked.end(), before);
  for (std::size_t i = 0; i < take; ++i) keep[ranked[i].robot][ranked[i].type][ranked[i].flow] = 1;
  for (RobotId r = 0; r < flows.flows.size(); ++r)
    for (std::size_t k = 0; k < flows.flows[r].size(); ++k)
      for (std::size_t f = 0; f < flows.flows[r][k].size(); ++f)
        if (keep[r][k][f])
          kept.flows[r][k].push_back(flows.flows[r][k][f]);
        else
          kept.complete = false;
  return kept;
}

RestrictedRuns solveRestricted(const Problem& problem, const FlowSet& flows, const FlowModel& model,
                               const std::vector<double>& penalty, std::size_t perDemand, TeamSolution incumbent,
                               const Termination& stop, const std::function<bool(const TeamSolution&)>& offer,
                               double mostFlows) {
  RestrictedRuns runs;
  std::size_t total = 0, demands = 0;
  for (const auto& perRobot : flows.flows)
    for (const auto& perType : perRobot) {
      total += perType.size();
      demands += perType.empty() ? 0 : 1;
    }
  double previous = 0;  // seconds the previous model took
  for (std::size_t k = perDemand; !stop.shouldStop(0); k *= 2) {
    // Beyond a tenth of the flows a restricted model is nearly as hard as the whole one,
    // which CBC solves next (B at 3 robots: 4.3 s without restricted models, 26 s with
    // models up to 1,024 flows per demand of its 1,184).
    if (runs.models > 0 && static_cast<double>(k * demands) > mostFlows * static_cast<double>(total)) break;
    FlowSet sub = restrictFlows(flows, model, penalty, k, &stop);
    if (stop.shouldStop(0)) break;
    const bool whole = sub.complete;
    const auto chosen = addSolutionFlows(sub, problem, incumbent);
    const FlowModel restricted(problem, sub);
    // Loading and presolving it do not look at the clock.
    if (stop.shouldStop(0) || !timeToLoad(stop.remainingSeconds(), restricted.milp().nonzeros())) break;
    // Half the time left to each model (a larger one follows), all of it to one that holds
    // every flow, but no more than 2 s and four times what the previous one took: a model
    // CBC cannot solve soon is as hard as the whole.
    MilpOptions options;
    const double left = stop.remainingSeconds().value_or(1e7);
    options.seconds = whole ? left : std::min(0.5 * left, 2.0 + 4 * previous);
    const double began = stop.elapsed();
    options.stop = &stop;
    if (const auto cols = restricted.columnsOf(chosen))
      options.cutoff = cols->second - 1e-7 * std::max(1.0, std::abs(cols->second));
    ++runs.models;
    runs.largestPerDemand = k;
    const MilpResult solved = solveMilp(restricted.milp(), options);
    previous = stop.elapsed() - began;
    if (solved.found()) {
      TeamSolution found = restricted.extract(solved.values);
      if (validate(problem, found).valid() && offer(found)) {
        runs.improved = true;
        incumbent = std::move(found);
      }
    }
    runs.wholeSolved = whole && solved.proven;
    if (whole || !solved.proven) break;  // a larger model would not be solved either
  }
  return runs;
}

}  // namespace sbcorla::detail
