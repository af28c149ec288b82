// sbcorla learn: EL, then harvesting of first-level chunks into the SCS repository.

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "file_plan.hpp"
#include "interrupt.hpp"
#include "open_repository.hpp"
#include "rounded.hpp"
#include "run_guard.hpp"
#include "sbcorla/chunks/learning.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/evolve/el_trace.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/service/learn_request.hpp"
#include "sbcorla/util/atomic_file.hpp"
#include "solver_flags.hpp"
#include "solver_options.hpp"
#include "validators.hpp"

namespace sbcorla::cli {

namespace {

constexpr double kDefaultTeacherSeconds = 10;  // solve's default

struct LearnOptions {
  std::string team, task, repo = "scs.db", trace, out, algo = "el";
  std::vector<std::string> settings;  // --set key=value
  std::optional<double> timeLimit;
  std::optional<double> memoryLimitMb;
  std::optional<std::uint64_t> seed;
  bool progress = false;
  SolverFlags el;
};

/// A rank other than 0 under mpirun: the teacher's islands that live here, and nothing
/// written (rank 0 has the repository).
int runTeacherOnly(const IslandRanks& ranks, service::SolveRequest teacher) {
  std::optional<service::SolveJob> job;
  bool refused = false;
  try {
    job.emplace(std::move(teacher));
  } catch (const service::RequestError&) {
    refused = true;  // rank 0 says why
  }
  if (anyRankFailed(ranks, refused)) return kBadInput;
  try {
    job->run();
  } catch (const std::logic_error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kFailure;
  }
  return kOk;
}

int runLearn(const LearnOptions& o) {
  // Under mpirun every rank runs the teacher's islands; rank 0 alone harvests, writes and
  // prints.
  IslandRanks ranks;
  try {
    ranks = islandRanks();
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kFailure;
  }
  FilePlan files;
  files.input("--team", o.team).input("--task", o.task);
  const Problem input =
      readProblem(o.team, o.task.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.task));
  if (o.el.needSumSchema) {
    if (ranks.leader())
      fmt::print("{} schema instances (SUM_SCHEMA, with the {} goal nodes: {})\n", schemaNodeCount(input),
                 input.team.robotCount(), schemaNodeCount(input) + input.team.robotCount());
    return kOk;
  }
  planRepository(files, "--repo", o.repo, true);
  files.output("--out", o.out).output("--trace", o.trace);
  const SolverEntry* entry = findSolver(o.algo);
  if (!entry) {
    fmt::print(stderr, "error: --algo must be one of {}, got '{}'\n", solverNames(), o.algo);
    return kBadInput;
  }
  // A teacher with generations (EL) has a trace, reports each generation, and ends by its own
  // budget; the others are stopped by a time limit.
  const bool el = entry->can.reportsGenerations;
  service::LearnRequest request;
  request.repository = o.repo;
  request.storeOptions = repositoryOptions();
  service::SolveRequest& teacher = request.teacher;
  teacher.problem = withLimits(input, o.el.maxSubteam, o.el.maxHelp);
  teacher.algorithm = o.algo;
  nlohmann::json& params = teacher.parameters;
  if (const auto error = applySolverFlags(*entry, o.el, params)) {
    fmt::print(stderr, "error: {}\n", *error);
    return kBadInput;
  }
  if (!el && !o.trace.empty()) {
    fmt::print(stderr, "error: --trace applies to --algo {} only (got --algo {})\n",
               solversWith(&SolverCapabilities::reportsGenerations), o.algo);
    return kBadInput;
  }
  if (o.seed) {
    if (!entry->accepts("seed")) {
      fmt::print(stderr, "error: --seed: --algo {} takes no seed\n", o.algo);
      return kBadInput;
    }
    params["seed"] = *o.seed;
  }
  if (const auto error = applySettings(*entry, o.settings, params)) {
    fmt::print(stderr, "error: {}\n", *error);
    return kBadInput;
  }
  const Problem& p = teacher.problem;
  const bool showProgress = ranks.leader() && (o.progress || ::isatty(STDERR_FILENO));
  std::vector<GenerationReport> trace;
  if (ranks.leader()) teacher.hooks = reportingHooks(p.team, showProgress, o.trace.empty() ? nullptr : &trace);
  teacher.islands = ranks.exchange;
  if (showProgress && !el) teacher.progress = progressLines(p.team);
  teacher.timeLimitSeconds = el ? o.timeLimit : o.timeLimit.value_or(kDefaultTeacherSeconds);
  teacher.memoryLimitMb = o.memoryLimitMb;
  const StopOnSignal signals;
  teacher.cancel = {signals.flag()};
  // The repository is opened for writing now, so that one that cannot take the chunks is
  // known before the teacher runs.
  if (!ranks.leader()) return runTeacherOnly(ranks, std::move(request.teacher));
  std::optional<service::LearnJob> job;
  std::optional<std::string> refused;
  try {
    job.emplace(std::move(request));
  } catch (const service::RequestError& e) {
    refused = e.what();
  } catch (...) {
    anyRankFailed(ranks, true);  // the other ranks must not wait for this one's islands
    throw;
  }
  if (anyRankFailed(ranks, refused.has_value())) {
    if (refused) fmt::print(stderr, "error: {}\n", *refused);
    return kBadInput;
  }
  service::LearnOutcome learned;
  try {
    learned = job->run();
  } catch (const std::logic_error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kFailure;
  }
  const Problem& solved = job->teacher().request().problem;
  const SolveResult& result = learned.teacher.result;
  if (!o.trace.empty()) writeFileAtomically(o.trace, elTraceCsv(trace));
  if (!o.out.empty()) writeSolutionFile(o.out, solved, result.solution, o.algo, learned.teacher.stats);
  // The fittest of a generation need not be the best solution (the order of solutions puts
  // more assigned robots first): the last progress line names the one that is kept.
  if (el) {
    const EvolutionFigures evolution = result.stats.evolution.value_or(EvolutionFigures{0, "?", 0.0});
    if (showProgress)
      fmt::print(stderr, "[{:8.2f} s] best solution over all generations: assigned {}/{}, cost {}\n",
                 result.stats.elapsedSeconds, result.figures.assigned.size(), solved.team.robotCount(),
                 roundedCost(result.figures.cost));
    fmt::print(
        "el: {} generations in {:.3f} s (stopped: {}), best fitness {:.4f}; best solution over all generations: {} of "
        "{} robots assigned, cost {:.10g}\n",
        evolution.generations, result.stats.elapsedSeconds, evolution.stop, evolution.bestFitness,
        result.figures.assigned.size(), solved.team.robotCount(), result.figures.cost);
  } else {
    fmt::print("{}: {} in {:.3f} s (stopped: {}), {}\n", o.algo, statusName(result.status), result.stats.elapsedSeconds,
               stopReasonName(result.stats.stoppedBy), figuresLine(solved.team, result.figures));
  }
  fmt::print("harvested {} distinct chunks: {} new, {} already in {} ({} in all)\n", learned.chunksHarvested,
             learned.chunks.added, learned.chunks.present, o.repo, learned.chunkTotal);
  fmt::print("harvested {} coalition templates: {} new, {} already in {} ({} in all)\n", learned.coalitionsHarvested,
             learned.coalitions.added, learned.coalitions.present, o.repo, learned.coalitionTotal);
  return kOk;
}

}  // namespace

Command addLearnCommand(CLI::App& root) {
  auto o = std::make_shared<LearnOptions>();
  CLI::App* app = root.add_subcommand(
      "learn",
      "Offline learning: run a teacher search (EL by default, Algorithm 3), then harvest the chunks of its best "
      "solution into the repository. Repeated runs on other teams accumulate in one repository.");
  app->add_option("--algo", o->algo,
                  "The teacher: any solver (" + solverNames() +
                      "); el (default) is Algorithm 3 with Table A.3, hybrid learns from the portfolio's best")
      ->capture_default_str();
  app->add_option("--set", o->settings, "KEY=VALUE: a parameter of --algo (see sbcorla params)");
  app->add_option("--team", o->team, "Team YAML file (or team + task)")->required()->check(CLI::ExistingFile);
  app->add_option("--task", o->task, "Task YAML file")->check(CLI::ExistingFile);
  app->add_option("--repo", o->repo, "SCS repository (SQLite file, created when missing)")->capture_default_str();
  addLockTimeoutOption(app);
  app->add_option("--trace", o->trace,
                  "Write one CSV row per generation: generation, best fitness, its cost, complexity, assigned "
                  "robots, fulfilled types, elapsed seconds, mean fitness");
  app->add_option("--out", o->out, "Also write the best solution (JSON, spec section 4)");
  app->add_option("--time-limit", o->timeLimit,
                  "Seconds (default: none for el, 10 for the others); the best so far is used when it runs out")
      ->check(nonNegativeFinite());
  app->add_option("--seed", o->seed, "Random seed (default 1)")->check(nonNegativeInteger());
  addMemoryLimitOption(app, o->memoryLimitMb);
  app->add_flag("--progress", o->progress, "Show progress on stderr (default: only when stderr is a terminal)");
  addSolverFlags(app, o->el);
  app->footer("Ctrl-C stops the teacher and harvests the best solution found so far.");
  return {app, [o] { return runLearn(*o); }, /*usesRanks=*/true};
}

}  // namespace sbcorla::cli
