// sbcorla solve: run one search and write the solution file (spec section 4).

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "draw_solution.hpp"
#include "file_plan.hpp"
#include "interrupt.hpp"
#include "open_repository.hpp"
#include "run_guard.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/service/solve_request.hpp"
#include "solver_flags.hpp"
#include "solver_options.hpp"
#include "validators.hpp"

namespace sbcorla::cli {

namespace {

struct SolveOptionsCli {
  std::string team, task, algo = "hybrid", out;
  DrawOptions draw;
  std::optional<std::string> repo, start;
  std::optional<double> gap;
  double timeLimit = 10;
  std::optional<double> memoryLimitMb;
  std::optional<std::uint64_t> trials, seed;
  std::optional<int> maxLocalNodes;
  std::vector<std::string> settings;  // --set key=value
  bool progress = false;
  SolverFlags el;
};

int runSolve(const SolveOptionsCli& o) {
  // --time-limit bounds the whole command: reading a thousand robots of YAML takes a third
  // of a second, which the search then does not get.
  const auto started = Termination::Clock::now();
  // Under mpirun every rank runs this command: EL's islands are spread over the ranks, and
  // rank 0 alone writes and prints.
  IslandRanks ranks;
  try {
    ranks = islandRanks();
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kFailure;
  }
  FilePlan files;
  files.input("--team", o.team).input("--task", o.task).input("--start", o.start.value_or(""));
  const Problem input =
      readProblem(o.team, o.task.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.task));
  if (o.el.needSumSchema) {
    if (ranks.leader())
      fmt::print("{} schema instances (SUM_SCHEMA, with the {} goal nodes: {})\n", schemaNodeCount(input),
                 input.team.robotCount(), schemaNodeCount(input) + input.team.robotCount());
    return kOk;
  }
  if (o.out.empty()) {
    fmt::print(stderr, "error: --out is required\n");
    return kBadInput;
  }
  files.output("--out", o.out);
  if (!o.draw.dot.empty()) files.output("--dot", o.draw.dot).output("--dot's SVG", svgBeside(o.draw.dot));
  const SolverEntry* entry = findSolver(o.algo);
  if (!entry) {
    fmt::print(stderr, "error: --algo must be one of {}, got '{}'\n", solverNames(), o.algo);
    return kBadInput;
  }
  for (const auto& [flag, given, key] :
       {std::tuple{"--gap", o.gap.has_value(), "gap"}, std::tuple{"--start", o.start.has_value(), "start"},
        std::tuple{"--trials", o.trials.has_value(), "trials"}, std::tuple{"--seed", o.seed.has_value(), "seed"},
        std::tuple{"--max-local-nodes", o.maxLocalNodes.has_value(), "max_local_nodes"}})
    if (given && !entry->accepts(key)) {
      fmt::print(stderr, "error: {} applies to --algo {} only (got --algo {})\n", flag, algorithmsTaking(key), o.algo);
      return kBadInput;
    }
  if (o.repo && entry->store == StoreUse::None) {
    fmt::print(stderr, "error: --repo applies to --algo {} only (got --algo {})\n",
               algorithmsWhere([](const SolverEntry& e) { return e.store != StoreUse::None; }), o.algo);
    return kBadInput;
  }
  service::SolveRequest request;
  request.problem = withLimits(input, o.el.maxSubteam, o.el.maxHelp);
  request.algorithm = o.algo;
  request.started = started;
  nlohmann::json& params = request.parameters;
  if (const auto error = applySolverFlags(*entry, o.el, params)) {
    fmt::print(stderr, "error: {}\n", *error);
    return kBadInput;
  }
  if (o.gap) params["gap"] = *o.gap;
  if (o.trials) params["trials"] = *o.trials;
  if (o.seed) params["seed"] = *o.seed;
  if (o.maxLocalNodes) params["max_local_nodes"] = *o.maxLocalNodes;
  if (const auto error = applySettings(*entry, o.settings, params)) {
    fmt::print(stderr, "error: {}\n", *error);
    return kBadInput;
  }
  if (entry->store != StoreUse::None) {
    request.repository = o.repo.value_or(entry->defaultStore);
    request.storeOptions = repositoryOptions();
    if (!request.repository.empty() && repositoryExists(request.repository))
      planRepository(files, "--repo", request.repository, false);
  }
  request.startFile = o.start.value_or("");
  request.timeLimitSeconds = o.timeLimit;
  request.memoryLimitMb = o.memoryLimitMb;
  request.islands = ranks.exchange;
  const bool showProgress = ranks.leader() && (o.progress || ::isatty(STDERR_FILENO));
  if (ranks.leader()) request.hooks = reportingHooks(request.problem.team, showProgress);
  if (showProgress && !entry->can.reportsGenerations) request.progress = progressLines(request.problem.team);
  const StopOnSignal signals;
  request.cancel = {signals.flag()};
  std::optional<service::SolveJob> job;
  std::optional<std::string> refused;
  try {
    job.emplace(std::move(request));
  } catch (const service::RequestError& e) {
    refused = e.what();
  }
  if (anyRankFailed(ranks, refused.has_value())) {
    if (refused && ranks.leader()) fmt::print(stderr, "error: {}\n", *refused);  // once, not per rank
    return kBadInput;
  }
  if (ranks.leader())
    for (const std::string& w : job->warnings()) fmt::print(stderr, "warning: {}\n", w);
  service::SolveOutcome outcome;
  try {
    outcome = job->run();
  } catch (const std::logic_error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kFailure;
  }
  if (!ranks.leader()) return kOk;
  if (outcome.outOfMemory) fmt::print(stderr, "error: {}\n", *outcome.outOfMemory);
  const Problem& p = job->request().problem;
  const SolveResult& result = outcome.result;
  writeSolutionFile(o.out, p, result.solution, result.figures, o.algo, outcome.stats);
  fmt::print("{}: {}, {}\n", o.algo, statusName(result.status), figuresLine(p.team, result.figures));
  for (const std::string& w : outcome.warnings) fmt::print(stderr, "warning: {}\n", w);
  fmt::print("{}\n", outcome.summary);
  if (!outcome.unserved.empty()) fmt::print(stderr, "note: {}\n", outcome.unserved);
  std::fflush(stdout);
  if (!o.draw.dot.empty()) drawSolution(p, result.solution, o.draw);
  // After a signal the user waits for the process to end (0.2 s promised): the plan is
  // written and the output flushed, so a large team's memory is left to the system to
  // reclaim rather than freed object by object (tens of milliseconds at 10,000 robots).
  if (signals.flag()->load()) {
    std::fflush(nullptr);
    std::_Exit(kOk);
  }
  return kOk;
}

}  // namespace

Command addSolveCommand(CLI::App& root) {
  auto o = std::make_shared<SolveOptionsCli>();
  CLI::App* app = root.add_subcommand("solve", "Run one search and write the solution file.");
  app->add_option("--team", o->team, "Team YAML file (or team + task)")->required()->check(CLI::ExistingFile);
  app->add_option("--task", o->task, "Task YAML file")->check(CLI::ExistingFile);
  std::string algos;
  for (const auto& e : solverRegistry()) algos += "\n  " + std::string(e.name) + ": " + std::string(e.summary);
  app->add_option("--algo", o->algo, "Search algorithm (default: hybrid, the portfolio):" + algos)
      ->capture_default_str();
  app->add_option("--out", o->out, "Solution JSON to write");
  addDrawOptions(app, o->draw);
  app->add_option("--time-limit", o->timeLimit, "Seconds; the best solution so far is returned when it runs out")
      ->check(nonNegativeFinite())
      ->capture_default_str();
  app->add_option("--trials", o->trials,
                  "Orderings to evaluate (CA: default all n!; RA, ERA: default 10000; ECA: default all robot-type "
                  "orderings; sensors: CA's orderings per sensor set, default 50)")
      ->check(nonNegativeInteger());
  app->add_option("--seed", o->seed, "Random seed (RA, EL, ERA, sensors; default 1)")->check(nonNegativeInteger());
  addLockTimeoutOption(app);
  app->add_option("--repo", o->repo,
                  "SCS repository the chunk searches read (ECA, ERA: default scs.db; hybrid: ECA joins when given)");
  app->add_option("--gap", o->gap, "Exact (and hybrid): stop within this relative cost gap of the bound (default 0)")
      ->check(CLI::Range(0.0, 0.999999));
  app->add_option("--start", o->start,
                  "Exact, hybrid and sensors: a solution file (e.g. from another solver) to start from; it must be "
                  "valid")
      ->check(CLI::ExistingFile);
  app->add_option("--set", o->settings,
                  "KEY=VALUE: a parameter of the chosen --algo by its registry name (repeatable), e.g. "
                  "--set max_placed=2000000 for exact; `sbcorla params --algo ALGO` lists them");
  app->add_option("--max-local-nodes", o->maxLocalNodes, "Bound on a robot's own nodes per potential solution (8)");
  addMemoryLimitOption(app, o->memoryLimitMb);
  app->add_flag("--progress", o->progress, "Show progress on stderr (default: only when stderr is a terminal)");
  addSolverFlags(app, o->el);
  app->footer(
      "Ctrl-C stops the search and writes the best solution found so far. A search that finds none "
      "writes the empty solution and exits 0.");
  return {app, [o] { return runSolve(*o); }, /*usesRanks=*/true};
}

}  // namespace sbcorla::cli
