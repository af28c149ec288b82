// The simulator: plan, execute with the true success probabilities, feed the outcomes
// back, apply the scheduled events; one row per episode.

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/online/online_session.hpp"
#include "sbcorla/online/scenario.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla {
namespace {

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  // splitmix64 finaliser over the running hash: order-sensitive, well spread.
  std::uint64_t z = h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t mix(std::uint64_t h, std::string_view s) {
  std::uint64_t f = 0xcbf29ce484222325ULL;  // FNV-1a
  for (unsigned char c : s) f = (f ^ c) * 0x100000001b3ULL;
  return mix(mix(h, f), s.size());
}

/// The declared type of a robot: its label, else the canonical string of its sensors.
std::string declaredType(const OnlineRobot& r) {
  return r.typeLabel.empty() ? canonicalRobotType(r.sensors) : r.typeLabel;
}

}  // namespace

std::string_view modeName(SimulationMode mode) {
  switch (mode) {
    case SimulationMode::Accommodation: return "accommodation";
    case SimulationMode::None: return "none";
    case SimulationMode::Oracle: return "oracle";
  }
  return "?";
}

std::optional<SimulationMode> parseMode(std::string_view name) {
  for (auto m : {SimulationMode::Accommodation, SimulationMode::None, SimulationMode::Oracle})
    if (modeName(m) == name) return m;
  return std::nullopt;
}

std::vector<EpisodeRow> simulate(const Scenario& scenario, SimulationMode mode, int episodes,
                                 const Termination& termination) {
  if (episodes <= 0) episodes = scenario.episodes;
  // Declared types by robot id: the initial team's and every robot that joins.
  std::map<std::string, std::string> types;
  {
    const TeamState initial(scenario.problem);
    for (const auto& r : initial.robots()) types[r.id] = declaredType(r);
    for (const auto& e : scenario.events)
      if (e.event.kind == OnlineEvent::Kind::Join) types.emplace(e.event.robot.id, declaredType(e.event.robot));
  }
  const auto truthOf = [&](const Team& team, RobotId r, SchemaId s) {
    const std::string& id = team.robot(r).id;
    const auto t = types.find(id);
    return scenario.trueSuccess(team.schema(s), id, t == types.end() ? team.robot(r).type : t->second);
  };

  OnlineParams params;
  params.improveAlgo = "ca";
  params.accommodation = scenario.accommodation;
  params.accommodation.enabled = mode == SimulationMode::Accommodation;
  params.repairSeconds = scenario.repairSeconds;
  OnlineSession session(scenario.problem, params);
  if (mode == SimulationMode::Oracle) {
    session.setBelief(
        [&](const Problem& p) {
          SuccessEstimates e;
          for (RobotId r = 0; r < p.team.robotCount(); ++r)
            for (SchemaId s : p.team.schemasOf(r)) {
              const double truth = std::clamp(truthOf(p.team, r, s), 1e-6, 1.0);
              if (truth != p.team.schema(s).success) e.set(r, s, truth);
            }
          return e;
        },
        "oracle");
  }

  std::vector<EpisodeRow> rows;
  std::uint64_t lastVersion = 0;  // the plan version the previous episode executed
  std::size_t next = 0;           // the next scheduled event
  double latency = 0;             // replans since the previous episode
  std::set<std::string> changed;
  const auto note = [&](const PlanVersion& v, std::uint64_t before) {
    if (v.version == before) return;
    latency += v.latencySeconds;
    changed.insert(v.change.robotsChanged.begin(), v.change.robotsChanged.end());
  };
  note(session.plan(), 0);

  for (int ep = 1; ep <= episodes && !termination.checkInherited(); ++ep) {
    const PlanVersion& plan = session.plan();
    const Problem& problem = session.problem();
    EpisodeRow row;
    row.mode = mode;
    row.episode = ep;
    row.robots = problem.team.robotCount();
    row.served = plan.figures.assigned.size();
    row.planCost = plan.figures.cost;
    row.planVersion = plan.version;
    row.replanLatencyMs = 1000 * latency;
    row.robotsChanged = changed.size();
    latency = 0;
    changed.clear();

    // Execute: each instance of a served robot's closure is drawn once.
    std::unordered_map<std::uint32_t, bool> drawn;
    OnlineEvent outcomes;
    outcomes.kind = OnlineEvent::Kind::Outcomes;
    outcomes.plan = plan.version;
    const auto draw = [&](std::uint32_t n) {
      if (const auto it = drawn.find(n); it != drawn.end()) return it->second;
      const SchemaInstance& node = plan.solution.nodes[n];
      const Team& team = problem.team;
      std::uint64_t h = mix(mix(scenario.seed, 0x51u), static_cast<std::uint64_t>(ep));
      h = mix(h, team.robot(node.robot).id);
      h = mix(h, team.schema(node.schema).name);
      h = mix(h, static_cast<std::uint64_t>(node.role));
      h = mix(h, node.about == kNoId ? std::string_view("-") : std::string_view(team.robot(node.about).id));
      const bool ok = Rng(h).uniform() < truthOf(team, node.robot, node.schema);
      drawn.emplace(n, ok);
      outcomes.outcomes.push_back({n, "", "", ok});
      return ok;
    };
    for (RobotId r : plan.figures.assigned) {
      bool all = true;
      for (std::uint32_t n : goalClosure(plan.solution, r)) all = draw(n) && all;  // draw every node
      if (all) ++row.missionsSucceeded;
    }
    row.successRate =
        row.robots == 0 ? 0.0 : static_cast<double>(row.missionsSucceeded) / static_cast<double>(row.robots);
    rows.push_back(row);
    lastVersion = plan.version;

    if (!outcomes.outcomes.empty()) note(session.apply(outcomes), lastVersion);
    for (; next < scenario.events.size() && scenario.events[next].episode <= ep; ++next) {
      if (scenario.events[next].episode < ep) continue;
      const std::uint64_t before = session.plan().version;
      try {
        note(session.apply(scenario.events[next].event), before);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(
            fmt::format("episode {}: {}: {}", ep, describe(scenario.events[next].event), e.what()));
      }
    }
    if (scenario.improveSeconds > 0) {
      const std::uint64_t before = session.plan().version;
      Termination t = termination.child();
      t.timeLimit(scenario.improveSeconds);
      session.improve(t);
      if (session.plan().version != before) {
        changed.insert(session.plan().change.robotsChanged.begin(), session.plan().change.robotsChanged.end());
        latency += session.plan().latencySeconds;
      }
    }
  }
  return rows;
}

}  // namespace sbcorla
