#include "el_options.hpp"
#include "validators.hpp"

#include <fmt/format.h>

#include "sbcorla/evolve/el_solver.hpp"

namespace sbcorla::cli {

void addElOptions(CLI::App* app, ElOptions& o) {
  ElParams& p = o.params;
  const std::string g = "EL (Table A.3)";
  const auto add = [&](const std::string& names, auto& field, const std::string& help) {
    CLI::Option* opt = app->add_option(names, field, help)->capture_default_str()->group(g);
    o.elOnly.push_back(opt);
    return opt;
  };
  add("-p,--population", p.population, "POPULATION: individuals per generation");
  add("--selected", p.selected, "xi: individuals selected for reproduction (0: 2/5 of -p, Table 4.1's 200 of 500)");
  add("-g,--generations", p.generations, "MAX_GENERATION: generations to evolve at most");
  add("-j,--no-improvement", p.noImprovement,
      "MAX_NO_IMPROVEMENT: stop after this many generations without a fitter best");
  add("-k,--connect-rate", p.connectRate, "CONNECT_RATE (kappa): intra-robot connection rate at initialisation");
  add("-o,--cs-connect-rate", p.csConnectRate, "CS_CONNECT_RATE (rho): inter-robot connection rate at initialisation");
  add("-r,--crossover-rate", p.crossoverRate, "CROSSOVER_RATE (gamma)");
  add("-m,--mutation-rate", p.mutationRate, "MUTATION_RATE (delta): chance a child gains or loses one connection");
  CLI::Option* v = app->add_option_function<int>(
                          "-v,--fp-not-tm",
                          [&p](int value) {
                            if (value != 0 && value != 1)
                              throw CLI::ValidationError("-v,--fp-not-tm",
                                                         "must be 1 (fitness-proportionate) or 0 "
                                                         "(tournament), got " +
                                                             std::to_string(value));
                            p.fitnessProportionate = value == 1;
                          },
                          "FP_NOT_TM: 1 fitness-proportionate selection, 0 tournament")
                       ->default_str("1")
                       ->group(g);
  o.elOnly.push_back(v);
  add("-w,--tm-selection-rate", p.tournamentRate, "TM_SELECTION_RATE: chance the fitter of two wins a tournament");
  add("-c,--weight-cost", p.weightCost, "WEIGHT_COST: fitness weight of the cost penalty");
  add("-x,--weight-complexity", p.weightComplexity, "WEIGHT_COMPLEXITY: fitness weight of the edge-count penalty");
  add("-q,--weight-utility", p.weightTypes, "WEIGHT_UTILITY: fitness weight of the delivered required types");
  add("-u,--weight-utility2", p.weightRobots, "WEIGHT_UTILITY2: fitness weight of the assigned robots");
  add("-d,--max-cost", p.maxCost, "MAX_COST: cost that normalises the cost term");
  add("-y,--max-complexity", p.maxComplexity, "MAX_COMPLEXITY: edge count that normalises the complexity term");
  add("-t,--max-utility", p.maxTypes, "MAX_UTILITY: delivered types that normalise the utility term");
  add("-e,--max-sensor-cost", p.maxSensorCost, "MAX_SENSOR_COST: warn about sensors dearer than this");
  CLI::Option* del = app->add_flag("--delete-alternate-ways", p.deleteAlternateWays,
                                   "delete_alternate_ways: before each evaluation, keep one random feed per input of "
                                   "every node and delete the others (Appendix A.3)")
                         ->group(g);
  o.elOnly.push_back(del);
  CLI::Option* keep = app->add_flag_function(
                             "--keep-going", [&p](std::int64_t) { p.stopWhenComplete = false; },
                             "keep evolving after a generation serves every robot (until -g, -j or the time limit)")
                          ->group(g);
  o.elOnly.push_back(keep);
  add("--threads", p.threads, "evaluation threads (0: all cores); results do not depend on it");
  CLI::Option* f =
      app->add_flag("-f,--need-sum-schema", o.needSumSchema,
                    "NEED_SUM_SCHEMA: print the number of schema instances of the EL graph "
                    "(SUM_SCHEMA) and exit; -n NUM_R and -s SUM_SCHEMA are computed from the team, not given")
          ->group(g);
  o.elOnly.push_back(f);
  app->add_option("-a,--mss", o.maxSubteam, "MSS: max sub-team size (default: the team's limits)")
      ->check(positiveFinite())
      ->group("Limits (every algorithm)");
  app->add_option("-b,--mth", o.maxHelp, "MTH: robots one robot may help at most (default: the team's limits)")
      ->check(positiveFinite())
      ->group("Limits (every algorithm)");
}

void attachElReporting(Solver& solver, const Team& team, bool showProgress) {
  auto* el = dynamic_cast<ElSolver*>(&solver.underlying());
  if (!el) return;
  el->onWarning([](const std::string& m) { fmt::print(stderr, "warning: {}\n", m); });
  if (showProgress)
    el->onGeneration([n = team.robotCount()](const ElGeneration& g, const TeamSolution&) {
      fmt::print(stderr,
                 "[{:8.2f} s] generation {:>4}: best fitness {:.4f} (the fittest: assigned {}/{}, cost {:.10g}, {} "
                 "edges)\n",
                 g.elapsedSeconds, g.generation, g.bestFitness, g.assigned, n, g.cost, g.complexity);
    });
}

CLI::Option* firstElOptionGiven(const ElOptions& o) {
  for (CLI::Option* opt : o.elOnly)
    if (opt->count() > 0) return opt;
  return nullptr;
}

}  // namespace sbcorla::cli
