#include "sbcorla/evolve/el_params.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace sbcorla {

const ParamTable<ElParams>& elParamTable() {
  static const ParamTable<ElParams> table = [] {
    ParamTable<ElParams> t("el");
    t.add("population", SBCORLA_FIELD(population), atLeast(2), "POPULATION: individuals per generation",
          "population (-p)")
        .flag("-p,--population", FlagKind::Value, "POPULATION: individuals per generation");
    t.add("selected", SBCORLA_FIELD(selected), atLeast(0),
          "individuals selected for reproduction (0: 2/5 of the population, Table 4.1's 200 of 500)")
        .flag("--selected", FlagKind::Value,
              "xi: individuals selected for reproduction (0: 2/5 of -p, Table 4.1's 200 of 500)");
    t.add("generations", SBCORLA_FIELD(generations), atLeast(1), "MAX_GENERATION: generations to evolve at most",
          "generations (-g)")
        .flag("-g,--generations", FlagKind::Value, "MAX_GENERATION: generations to evolve at most");
    t.add("no_improvement", SBCORLA_FIELD(noImprovement), atLeast(1),
          "MAX_NO_IMPROVEMENT: generations without a fitter best before stopping",
          "generations without improvement (-j)")
        .flag("-j,--no-improvement", FlagKind::Value,
              "MAX_NO_IMPROVEMENT: stop after this many generations without a fitter best");
    t.add("connect_rate", SBCORLA_FIELD(connectRate), between(0.0, 1.0),
          "CONNECT_RATE, kappa: chance of each connection within a robot in a random genome",
          "intra-robot connection rate (-k)")
        .flag("-k,--connect-rate", FlagKind::Value,
              "CONNECT_RATE (kappa): intra-robot connection rate at initialisation");
    t.add("cs_connect_rate", SBCORLA_FIELD(csConnectRate), between(0.0, 1.0),
          "CS_CONNECT_RATE, rho: chance of each connection between robots in a random genome",
          "inter-robot connection rate (-o)")
        .flag("-o,--cs-connect-rate", FlagKind::Value,
              "CS_CONNECT_RATE (rho): inter-robot connection rate at initialisation");
    t.add("crossover_rate", SBCORLA_FIELD(crossoverRate), between(0.0, 1.0),
          "CROSSOVER_RATE, gamma: chance that two parents are crossed (Figure 4.1)", "crossover rate (-r)")
        .flag("-r,--crossover-rate", FlagKind::Value, "CROSSOVER_RATE (gamma)");
    t.add("mutation_rate", SBCORLA_FIELD(mutationRate), between(0.0, 1.0),
          "MUTATION_RATE, delta: chance that a child has one connection changed", "mutation rate (-m)")
        .flag("-m,--mutation-rate", FlagKind::Value,
              "MUTATION_RATE (delta): chance a child gains or loses one connection");
    t.addFlag("fitness_proportionate", SBCORLA_FIELD(fitnessProportionate),
              "FP_NOT_TM: fitness-proportionate selection (false: tournament)")
        .flag("-v,--fp-not-tm", FlagKind::Value, "FP_NOT_TM: 1 fitness-proportionate selection, 0 tournament");
    t.add("tournament_rate", SBCORLA_FIELD(tournamentRate), between(0.0, 1.0),
          "TM_SELECTION_RATE: chance the fitter of two wins a tournament", "tournament selection rate (-w)")
        .flag("-w,--tm-selection-rate", FlagKind::Value,
              "TM_SELECTION_RATE: chance the fitter of two wins a tournament");
    t.add("weight_cost", SBCORLA_FIELD(weightCost), atLeast(0.0), "WEIGHT_COST: weight of the cost term of the fitness",
          "cost weight (-c)")
        .flag("-c,--weight-cost", FlagKind::Value, "WEIGHT_COST: fitness weight of the cost penalty");
    t.add("weight_complexity", SBCORLA_FIELD(weightComplexity), atLeast(0.0),
          "WEIGHT_COMPLEXITY: weight of the complexity (edges) term", "complexity weight (-x)")
        .flag("-x,--weight-complexity", FlagKind::Value, "WEIGHT_COMPLEXITY: fitness weight of the edge-count penalty");
    t.add("weight_types", SBCORLA_FIELD(weightTypes), atLeast(0.0), "WEIGHT_UTILITY: fulfilled required types",
          "fulfilled-types weight (-q)")
        .flag("-q,--weight-utility", FlagKind::Value, "WEIGHT_UTILITY: fitness weight of the delivered required types");
    t.add("weight_robots", SBCORLA_FIELD(weightRobots), atLeast(0.0), "WEIGHT_UTILITY2: robots reaching their goal",
          "assigned-robots weight (-u)")
        .flag("-u,--weight-utility2", FlagKind::Value, "WEIGHT_UTILITY2: fitness weight of the assigned robots");
    t.add("max_cost", SBCORLA_FIELD(maxCost), above(0.0), "MAX_COST: normalises the cost term", "maximum cost (-d)")
        .flag("-d,--max-cost", FlagKind::Value, "MAX_COST: cost that normalises the cost term");
    t.add("max_complexity", SBCORLA_FIELD(maxComplexity), above(0.0), "MAX_COMPLEXITY: normalises the complexity term",
          "maximum complexity (-y)")
        .flag("-y,--max-complexity", FlagKind::Value, "MAX_COMPLEXITY: edge count that normalises the complexity term");
    t.add("max_types", SBCORLA_FIELD(maxTypes), above(0.0), "MAX_UTILITY: normalises the fulfilled-types term",
          "maximum fulfilled types (-t)")
        .flag("-t,--max-utility", FlagKind::Value, "MAX_UTILITY: delivered types that normalise the utility term");
    t.add("max_sensor_cost", SBCORLA_FIELD(maxSensorCost), above(0.0),
          "MAX_SENSOR_COST: a sensor dearer than this is warned of", "maximum sensor cost (-e)")
        .flag("-e,--max-sensor-cost", FlagKind::Value, "MAX_SENSOR_COST: warn about sensors dearer than this");
    t.addOptional("max_subteam", SBCORLA_FIELD(maxSubteam), atLeast(1), "MSS (unset: the team's limits)",
                  "maximum sub-team size (-a)");
    t.addOptional("max_help", SBCORLA_FIELD(maxHelp), atLeast(1), "MTH (unset: the team's limits)",
                  "maximum robots helped (-b)");
    t.addFlag("delete_alternate_ways", SBCORLA_FIELD(deleteAlternateWays), "delete_alternate_ways of Appendix A.3")
        .flag("--delete-alternate-ways", FlagKind::SetsTrue,
              "delete_alternate_ways: before each evaluation, keep one random feed per input of every node and delete "
              "the others (Appendix A.3)");
    t.addFlag("stop_when_complete", SBCORLA_FIELD(stopWhenComplete),
              "stop as soon as a pruned individual serves every robot (Algorithm 3)")
        .flag("--keep-going", FlagKind::SetsFalse,
              "keep evolving after a generation serves every robot (until -g, -j or the time limit)");
    t.add("seed", SBCORLA_FIELD(seed), anyValue<std::uint64_t>(), "random seed");
    t.add("threads", SBCORLA_FIELD(threads), atLeast(0),
          "evaluation threads (0: all cores); results do not depend on it")
        .flag("--threads", FlagKind::Value, "evaluation threads (0: all cores); results do not depend on it");
    t.add("islands", SBCORLA_FIELD(islands), atLeast(1),
          "K: populations (islands) evolved side by side, -p individuals each, with migration along a ring; 1: "
          "Algorithm 3's single population",
          "islands (--islands)")
        .flag("--islands", FlagKind::Value,
              "K: populations of -p individuals each, evolved side by side (threads, or MPI ranks under mpirun); 1: "
              "one population");
    t.add("migration_interval", SBCORLA_FIELD(migrationInterval), atLeast(1),
          "M: generations between migrations of the islands (islands > 1)", "migration interval (--migration-interval)")
        .flag("--migration-interval", FlagKind::Value, "M: generations between migrations (--islands > 1)");
    t.add("migrants", SBCORLA_FIELD(migrants), atLeast(0),
          "individuals each island sends to the next every M generations: its fittest replace the receiver's least "
          "fit (0: no migration)",
          "migrants (--migrants)")
        .flag("--migrants", FlagKind::Value,
              "fittest individuals each island sends to the next of the ring every M generations (0: none)");
    t.rule([](const ElParams& p) {
      if (p.selected == 1)
        throw std::invalid_argument(fmt::format(
            "individuals selected for reproduction (--selected, 0 for 2/5 of -p) must be >= 2, got {}", p.selected));
      if (p.selected > p.population)
        throw std::invalid_argument(
            fmt::format("individuals selected for reproduction ({}) must not exceed the population (-p {})", p.selected,
                        p.population));
      // The receiver keeps at least its own fittest: migrants replace the least fit only.
      if (p.islands > 1 && p.migrants >= p.population)
        throw std::invalid_argument(
            fmt::format("migrants (--migrants {}) must be fewer than the population of an island (-p {})", p.migrants,
                        p.population));
    });
    return t;
  }();
  return table;
}

void ElParams::validate() const { elParamTable().check(*this); }

const std::vector<std::string_view>& elParamNames() {
  static const std::vector<std::string_view> names = elParamTable().keys();
  return names;
}

ElParams elParamsFromJson(const nlohmann::json& params) { return elParamTable().fromJson(params); }

nlohmann::json toJson(const ElParams& params) { return elParamTable().toJson(params); }

}  // namespace sbcorla
