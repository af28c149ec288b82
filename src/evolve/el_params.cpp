#include "sbcorla/evolve/el_params.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace sbcorla {

const ParamTable<ElParams>& elParamTable() {
  static const ParamTable<ElParams> table = [] {
    ParamTable<ElParams> t("el");
    t.add("population", [](auto& p) -> auto& { return p.population; }, atLeast(2), "POPULATION: individuals",
          "population (-p)");
    t.add("selected", [](auto& p) -> auto& { return p.selected; }, atLeast(0),
          "individuals selected for reproduction (0: 2/5 of the population, Table 4.1's 200 of 500)");
    t.add("generations", [](auto& p) -> auto& { return p.generations; }, atLeast(1),
          "MAX_GENERATION: generations to evolve at most", "generations (-g)");
    t.add("no_improvement", [](auto& p) -> auto& { return p.noImprovement; }, atLeast(1),
          "MAX_NO_IMPROVEMENT: generations without a fitter best before stopping",
          "generations without improvement (-j)");
    t.add("connect_rate", [](auto& p) -> auto& { return p.connectRate; }, between(0.0, 1.0),
          "CONNECT_RATE: intra-robot connection rate", "intra-robot connection rate (-k)");
    t.add("cs_connect_rate", [](auto& p) -> auto& { return p.csConnectRate; }, between(0.0, 1.0),
          "CS_CONNECT_RATE: inter-robot connection rate", "inter-robot connection rate (-o)");
    t.add("crossover_rate", [](auto& p) -> auto& { return p.crossoverRate; }, between(0.0, 1.0),
          "CROSSOVER_RATE", "crossover rate (-r)");
    t.add("mutation_rate", [](auto& p) -> auto& { return p.mutationRate; }, between(0.0, 1.0), "MUTATION_RATE",
          "mutation rate (-m)");
    t.addFlag("fitness_proportionate", [](auto& p) -> auto& { return p.fitnessProportionate; },
              "FP_NOT_TM: fitness-proportionate selection (false: tournament)");
    t.add("tournament_rate", [](auto& p) -> auto& { return p.tournamentRate; }, between(0.0, 1.0),
          "TM_SELECTION_RATE: chance the fitter of two wins a tournament", "tournament selection rate (-w)");
    t.add("weight_cost", [](auto& p) -> auto& { return p.weightCost; }, atLeast(0.0), "WEIGHT_COST",
          "cost weight (-c)");
    t.add("weight_complexity", [](auto& p) -> auto& { return p.weightComplexity; }, atLeast(0.0),
          "WEIGHT_COMPLEXITY", "complexity weight (-x)");
    t.add("weight_types", [](auto& p) -> auto& { return p.weightTypes; }, atLeast(0.0),
          "WEIGHT_UTILITY: fulfilled required types", "fulfilled-types weight (-q)");
    t.add("weight_robots", [](auto& p) -> auto& { return p.weightRobots; }, atLeast(0.0),
          "WEIGHT_UTILITY2: robots reaching their goal", "assigned-robots weight (-u)");
    t.add("max_cost", [](auto& p) -> auto& { return p.maxCost; }, above(0.0), "MAX_COST: normalises the cost term",
          "maximum cost (-d)");
    t.add("max_complexity", [](auto& p) -> auto& { return p.maxComplexity; }, above(0.0),
          "MAX_COMPLEXITY: normalises the complexity term", "maximum complexity (-y)");
    t.add("max_types", [](auto& p) -> auto& { return p.maxTypes; }, above(0.0),
          "MAX_UTILITY: normalises the fulfilled-types term", "maximum fulfilled types (-t)");
    t.add("max_sensor_cost", [](auto& p) -> auto& { return p.maxSensorCost; }, above(0.0),
          "MAX_SENSOR_COST: a sensor dearer than this is warned of", "maximum sensor cost (-e)");
    t.addOptional("max_subteam", [](auto& p) -> auto& { return p.maxSubteam; }, atLeast(1),
                  "MSS (unset: the team's limits)", "maximum sub-team size (-a)");
    t.addOptional("max_help", [](auto& p) -> auto& { return p.maxHelp; }, atLeast(1),
                  "MTH (unset: the team's limits)", "maximum robots helped (-b)");
    t.addFlag("delete_alternate_ways", [](auto& p) -> auto& { return p.deleteAlternateWays; },
              "delete_alternate_ways of Appendix A.3");
    t.addFlag("stop_when_complete", [](auto& p) -> auto& { return p.stopWhenComplete; },
              "stop as soon as a pruned individual serves every robot (Algorithm 3)");
    t.add("seed", [](auto& p) -> auto& { return p.seed; }, anyValue<std::uint64_t>(), "random seed");
    t.add("threads", [](auto& p) -> auto& { return p.threads; }, atLeast(0),
          "evaluation threads (0: all cores); results do not depend on it");
    t.rule([](const ElParams& p) {
      if (p.selected == 1)
        throw std::invalid_argument(fmt::format(
            "individuals selected for reproduction (--selected, 0 for 2/5 of -p) must be >= 2, got {}", p.selected));
      if (p.selected > p.population)
        throw std::invalid_argument(
            fmt::format("individuals selected for reproduction ({}) must not exceed the population (-p {})",
                        p.selected, p.population));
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
