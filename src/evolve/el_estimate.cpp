#include "sbcorla/evolve/el_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <fmt/format.h>

namespace sbcorla {

namespace {
// Measured here (RelWithDebInfo, docs/scale.md): application A at 1,000 robots has 2.0e6
// connections, and its first generation of 500 on two threads took 10 s on a quiet
// machine, 2e-8 s per connection and individual.
constexpr double kSecondsPerConnectionAndGenome = 2e-8;
// Building the space (connections, their in/out indexes, sorted), the pruners' tables and
// the first pruning's memo: A at 2,500 robots (1.25e7 connections) took 16 s on this
// machine under a load of 7 on its two cores, about 5 s quiet; B at 2,500 robots (2e7)
// took about 17 s quiet, where 4e-7 per connection had let it start and end 8.8 s late.
constexpr double kSpaceSecondsPerConnection = 8.5e-7;
// The connection (16 bytes), its two index entries (8), the vector's growth while built.
constexpr double kSpaceBytesPerConnection = 48;
// A pruner's tables per worker (its bounds and memo over the space's nodes and links).
constexpr double kPrunerBytesPerConnection = 48;
// Three generations alive at once: the population, the previous one, the next being bred.
constexpr double kGenerationsAlive = 3;
// A pruned individual's solution and figures, per robot.
constexpr double kEvaluatedBytesPerRobot = 200;

std::string gigabytes(double bytes) { return fmt::format("{:.2f} GB", bytes / (1024.0 * 1024.0 * 1024.0)); }
}  // namespace

double ElEstimate::seconds(std::size_t population) const {
  const double perWorker =
      std::ceil(static_cast<double>(population) / static_cast<double>(std::max<std::size_t>(1, workers)));
  return spaceSeconds + perWorker * genomeSeconds;
}

std::size_t ElEstimate::fittingPopulation(std::size_t population, const ResourceBudget& budget) const {
  std::size_t fit = population;
  if (budget.bytes) {
    const std::uint64_t left = *budget.bytes > spaceBytes ? *budget.bytes - spaceBytes : 0;
    fit = std::min<std::size_t>(fit, genomeBytes > 0 ? static_cast<std::size_t>(left / genomeBytes) : fit);
  }
  if (budget.seconds) {
    const double left = *budget.seconds - spaceSeconds;
    const double rounds = genomeSeconds > 0 ? std::floor(std::max(0.0, left) / genomeSeconds) : 1e18;
    fit =
        std::min<std::size_t>(fit, static_cast<std::size_t>(std::min(rounds, 1e9)) * std::max<std::size_t>(1, workers));
  }
  constexpr std::size_t kFewest = 2;  // crossover needs two parents
  return fit >= kFewest ? fit : 0;
}

ElEstimate estimateEl(const Problem& problem, std::size_t workers) {
  const Team& team = problem.team;
  const std::size_t n = team.robotCount();
  // Robots per channel schema: each has a send and a receive node, linked to every other's.
  std::unordered_map<SchemaId, std::uint64_t> holders;
  double local = 0;
  for (RobotId r = 0; r < n; ++r) {
    std::size_t nodes = 1;  // the goal
    for (SchemaId s : team.schemasOf(r)) {
      const bool channel = team.schema(s).isCommunication();
      nodes += channel ? 2 : 1;
      if (channel) ++holders[s];
    }
    local += static_cast<double>(nodes * nodes);  // at most every ordered pair of its nodes
  }
  double links = 0;
  for (const auto& [schema, k] : holders) links += static_cast<double>(k) * static_cast<double>(k - 1);
  ElEstimate e;
  e.workers = std::max<std::size_t>(1, workers);
  const double connections = local + links;
  e.connections = static_cast<std::uint64_t>(connections);
  e.spaceBytes = static_cast<std::uint64_t>(
      connections * (kSpaceBytesPerConnection + kPrunerBytesPerConnection * static_cast<double>(e.workers)));
  e.genomeBytes = static_cast<std::uint64_t>(kGenerationsAlive * std::ceil(connections / 64) * 8 +
                                             kEvaluatedBytesPerRobot * static_cast<double>(n));
  e.spaceSeconds = kSpaceSecondsPerConnection * connections;
  e.genomeSeconds = kSecondsPerConnectionAndGenome * connections;
  return e;
}

std::optional<std::string> elMisfit(const ElEstimate& e, std::size_t population, const ResourceBudget& budget) {
  const double bytes = static_cast<double>(e.bytes(population));
  if (budget.bytes && bytes > static_cast<double>(*budget.bytes))
    return fmt::format("a population of {} over {:.2g} connections needs about {}, more than the {} of memory left",
                       population, static_cast<double>(e.connections), gigabytes(bytes),
                       gigabytes(static_cast<double>(*budget.bytes)));
  const double seconds = e.seconds(population);
  if (budget.seconds && seconds > *budget.seconds)
    return fmt::format(
        "a first generation of {} over {:.2g} connections takes about {:.1f} s on {} thread(s), more than the "
        "{:.1f} s it may take",
        population, static_cast<double>(e.connections), seconds, e.workers, *budget.seconds);
  return std::nullopt;
}

}  // namespace sbcorla
