#include "solver_options.hpp"

#include <cstdio>

#include <fmt/format.h>

#include "sbcorla/cluster/mpi_island_exchange.hpp"

namespace sbcorla::cli {

IslandRanks islandRanks() {
  IslandRanks ranks;
  if (MpiWorld::launchedRanks() <= 1) return ranks;
  ranks.world = std::make_unique<MpiWorld>();
  ranks.exchange = std::make_shared<MpiIslandExchange>(*ranks.world);
  return ranks;
}

bool anyRankFailed(const IslandRanks& ranks, bool failed) {
  return ranks.world ? ranks.world->anyTrue(failed) : failed;
}

std::optional<std::string> applySettings(const SolverEntry& entry, const std::vector<std::string>& settings,
                                         nlohmann::json& params) {
  for (const std::string& setting : settings) {
    const auto eq = setting.find('=');
    const std::string key = setting.substr(0, eq);
    if (eq == std::string::npos || key.empty()) return fmt::format("--set expects KEY=VALUE, got '{}'", setting);
    if (!entry.accepts(key)) {
      std::string keys;
      for (const ParamInfo& k : entry.parameters) keys += (keys.empty() ? "" : ", ") + k.key;
      return fmt::format("--set {}: --algo {} has no parameter '{}' (it has: {}{})", setting, entry.name, key, keys,
                         entry.can.portfolio ? "; and NAME.KEY, a parameter KEY of member NAME" : "");
    }
    params[key] = settingValue(entry, key, std::string_view(setting).substr(eq + 1));
  }
  return std::nullopt;
}

std::string figuresLine(const Team& team, const SolutionFigures& f) {
  return fmt::format("{} of {} robots assigned, cost {:.10g}, success probability {:.6g}", f.assigned.size(),
                     team.robotCount(), f.cost, f.successProbability);
}

ProgressFn progressLines(const Team& team) {
  return [&team](const ProgressEvent& e) {
    const std::string best = e.best ? figuresLine(team, *e.best) : std::string("none yet");
    if (!e.source.empty())
      fmt::print(stderr, "[{:8.2f} s] {}: {}\n", e.elapsedSeconds, e.source, best);
    else
      fmt::print(stderr, "[{:8.2f} s] {} iterations, best: {}\n", e.elapsedSeconds, e.iterations, best);
  };
}

}  // namespace sbcorla::cli
