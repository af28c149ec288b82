#pragma once
/// @file el_params.hpp
/// @brief Parameters of EL, the evolutionary search (Algorithm 3), with the defaults of the
/// dissertation's Table A.3; each field names its command-line tag.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief EL parameters. Defaults are Table A.3's (Table 4.1 for the number selected).
struct ElParams {
  int population = 500;  ///< -p POPULATION
  /// ξ: individuals selected for reproduction. 0 (the default) means 2/5 of the population,
  /// Table 4.1's 200 of 500, so that -p alone keeps the table's proportion.
  int selected = 0;
  int generations = 100;             ///< -g MAX_GENERATION
  int noImprovement = 20;            ///< -j MAX_NO_IMPROVEMENT
  double connectRate = 0.8;          ///< -k CONNECT_RATE, κ: intra-robot connection rate
  double csConnectRate = 0.8;        ///< -o CS_CONNECT_RATE, ρ: inter-robot connection rate
  double crossoverRate = 0.6;        ///< -r CROSSOVER_RATE, γ
  double mutationRate = 0.005;       ///< -m MUTATION_RATE, δ
  bool fitnessProportionate = true;  ///< -v FP_NOT_TM: 1 fitness-proportionate, 0 tournament
  double tournamentRate = 0.8;       ///< -w TM_SELECTION_RATE: chance the fitter of two wins
  double weightCost = 0.2;           ///< -c WEIGHT_COST
  double weightComplexity = 0.4;     ///< -x WEIGHT_COMPLEXITY
  double weightTypes = 0.0;          ///< -q WEIGHT_UTILITY: fulfilled required types
  double weightRobots = 0.4;         ///< -u WEIGHT_UTILITY2: robots reaching their goal
  double maxCost = 30;               ///< -d MAX_COST
  double maxComplexity = 200;        ///< -y MAX_COMPLEXITY
  double maxTypes = 50;              ///< -t MAX_UTILITY
  double maxSensorCost = 30;         ///< -e MAX_SENSOR_COST
  std::optional<int> maxSubteam;     ///< -a MSS (default: the team's limits)
  std::optional<int> maxHelp;        ///< -b MTH (default: the team's limits)
  bool deleteAlternateWays = false;  ///< delete_alternate_ways (Appendix A.3)
  /// Stop as soon as a pruned individual serves every robot (Algorithm 3). False keeps
  /// evolving to -g/-j/time limit, for cheaper complete solutions or benchmarking.
  bool stopWhenComplete = true;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all cores; results do not depend on it
  /// K: populations evolved side by side (the island model), each of `population`
  /// individuals from a random stream of its own; 1 is the single population of Algorithm 3.
  /// Results depend on the seed and K, not on the threads or MPI ranks that run them.
  int islands = 1;
  int migrationInterval = 10;  ///< M: generations between migrations (islands > 1)
  /// Individuals each island sends to the next one of the ring every M generations: its
  /// fittest, replacing the receiver's least fit (islands > 1; 0: islands never exchange).
  int migrants = 2;

  /// @brief Throws std::invalid_argument naming the parameter, its range and the value
  /// ("mutation rate (-m) must be in [0, 1], got 1.3").
  void validate() const;

  /// @brief ξ as used: `selected`, or 2/5 of the population (at least 2) when it is 0.
  [[nodiscard]] int selectedCount() const { return selected > 0 ? selected : std::max(2, population * 2 / 5); }
};

/// @brief The table of ElParams: keys, ranges, Table A.3's defaults and tags.
const ParamTable<ElParams>& elParamTable();
/// @brief The JSON keys of ElParams (`population`, `mutation_rate`, ...), in Table A.3 order.
const std::vector<std::string_view>& elParamNames();
/// @brief ElParams from a JSON object of those keys (others rejected); missing keys keep
/// their defaults. Throws std::invalid_argument for an unknown key, a wrong JSON type or a
/// value `validate()` rejects.
ElParams elParamsFromJson(const nlohmann::json& params);
/// @brief Every field under its key (optional limits only when set).
nlohmann::json toJson(const ElParams& params);

}  // namespace sbcorla
