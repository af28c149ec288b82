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
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "el_options.hpp"
#include "file_plan.hpp"
#include "interrupt.hpp"
#include "open_repository.hpp"
#include "run_guard.hpp"
#include "sbcorla/chunks/chunk_use.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/io/dot_export.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/util/atomic_file.hpp"
#include "solver_options.hpp"
#include "validators.hpp"

namespace sbcorla::cli {

namespace {

struct SolveOptionsCli {
  std::string team, task, algo = "hybrid", out, dot;
  std::optional<std::string> repo, start;
  std::optional<double> gap;
  double timeLimit = 10;
  std::optional<double> memoryLimitMb;
  std::optional<std::uint64_t> trials, seed;
  std::optional<int> maxLocalNodes;
  std::vector<std::string> settings;  // --set key=value
  bool progress = false;
  ElOptions el;
};

/// "exact, hybrid and sensors": the algorithms whose entry `has`, in alphabetical order.
template <class Has>
std::string algorithmsWhere(Has has) {
  std::vector<std::string> names;
  for (const SolverEntry& e : solverRegistry())
    if (has(e)) names.emplace_back(e.name);
  std::sort(names.begin(), names.end());
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : (i + 1 == names.size() ? " and " : ", ")) + names[i];
  return out;
}

/// The algorithms that take parameter `key`.
std::string algorithmsTaking(std::string_view key) {
  return algorithmsWhere([&](const SolverEntry& e) { return e.accepts(key); });
}

/// The algorithms that read a learned store (--repo).
std::string algorithmsReadingStores() {
  return algorithmsWhere([](const SolverEntry& e) { return e.store != StoreUse::None; });
}

/// Seconds kept from the search for validating and writing the solution: about 0.15 ms per
/// robot (B at 1,000 robots: 0.16 s), at most 2% of the time limit.
double writeReserve(const Problem& p, double timeLimit) {
  constexpr double kSecondsPerRobot = 1.5e-4;
  constexpr double kMostOfTheLimit = 0.02;
  return std::min(kSecondsPerRobot * static_cast<double>(p.team.robotCount()), kMostOfTheLimit * timeLimit);
}

/// Which robots the solution leaves unserved, and what limited the search.
void reportUnserved(const Problem& p, const SolveResult& result) {
  const std::size_t n = p.team.robotCount(), served = result.figures.assigned.size();
  if (served == n) return;
  std::vector<bool> assigned(n, false);
  for (RobotId r : result.figures.assigned) assigned[r] = true;
  constexpr std::size_t kNamed = 8;
  std::string names;
  std::size_t named = 0;
  for (RobotId r = 0; r < n && named < kNamed; ++r)
    if (!assigned[r]) names += (named++ ? " " : "") + p.team.robot(r).id;
  if (n - served > kNamed) names += " ...";
  const StopReason why = result.stats.stoppedBy;
  const std::string limit =
      why == StopReason::Completed || why == StopReason::IterationLimit
          ? fmt::format("no plan the search tried serves them within the team's limits (MSS {}, MTH {})",
                        p.team.limits().maxSubteam, p.team.limits().maxHelp)
          : fmt::format("the search stopped ({}) before serving them; more time, or --algo hybrid, may serve more",
                        stopReasonName(why));
  fmt::print(stderr, "note: {} of {} robots not served ({}): {}\n", n - served, n, names, limit);
}

int runSolve(const SolveOptionsCli& o) {
  // --time-limit bounds the whole command: reading a thousand robots of YAML takes a third
  // of a second, which the search then does not get.
  const Termination sinceStart;
  FilePlan files;
  files.input("--team", o.team).input("--task", o.task).input("--start", o.start.value_or(""));
  const Problem input =
      readProblem(o.team, o.task.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.task));
  if (o.el.needSumSchema) {
    fmt::print("{} schema instances (SUM_SCHEMA, with the {} goal nodes: {})\n", schemaNodeCount(input),
               input.team.robotCount(), schemaNodeCount(input) + input.team.robotCount());
    return kOk;
  }
  if (CLI::Option* given = firstElOptionGiven(o.el); given && o.algo != "el") {
    fmt::print(stderr, "error: {} applies to --algo el only (got --algo {})\n", given->get_name(), o.algo);
    return kBadInput;
  }
  if (o.out.empty()) {
    fmt::print(stderr, "error: --out is required\n");
    return kBadInput;
  }
  files.output("--out", o.out);
  if (!o.dot.empty()) files.output("--dot", o.dot).output("--dot's SVG", svgBeside(o.dot));
  const Problem p = withLimits(input, o.el.maxSubteam, o.el.maxHelp);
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
    fmt::print(stderr, "error: --repo applies to --algo {} only (got --algo {})\n", algorithmsReadingStores(), o.algo);
    return kBadInput;
  }
  nlohmann::json params = o.algo == "el" ? toJson(o.el.params) : nlohmann::json::object();
  if (o.gap) params["gap"] = *o.gap;
  if (o.start) params["start"] = *o.start;
  if (o.trials) params["trials"] = *o.trials;
  if (o.seed) params["seed"] = *o.seed;
  if (o.maxLocalNodes) params["max_local_nodes"] = *o.maxLocalNodes;
  if (const auto error = applySettings(*entry, o.settings, params)) {
    fmt::print(stderr, "error: {}\n", *error);
    return kBadInput;
  }
  std::string chunkRepo;  // the repository a chunk search reads, whose uses are counted after it
  SolverContext context;
  if (entry->store != StoreUse::None) {
    const std::string repo = o.repo.value_or(std::string(entry->defaultStore));
    const bool exists = !repo.empty() && repositoryExists(repo);
    if (!repo.empty() && !exists) {
      if (entry->store == StoreUse::Requires) {
        fmt::print(stderr, "error: {}: --repo: no such repository (learn chunks first: sbcorla learn --repo {})\n",
                   repo, repo);
        return kBadInput;
      }
      fmt::print(stderr, "warning: {}: --repo: no such repository; {} runs without chunks\n", repo, o.algo);
    }
    if (exists) {
      planRepository(files, "--repo", repo, false);
      context.store = openRepository(repo, false);  // schema checked before the search, which only reads
      if (entry->recordsChunkUse) chunkRepo = repo;
    }
  }
  if (o.start) {
    try {
      const TeamSolution start = readStartSolution(p, *o.start);
      if (const ValidationReport r = validate(p, start); !r.valid())
        throw InputError(*o.start, 0, 0, "--start must be a valid solution, got: " + r.violations.front().message);
    } catch (const std::invalid_argument& e) {
      std::string why = e.what();
      if (why.starts_with(*o.start + ": ")) why.erase(0, o.start->size() + 2);
      throw InputError(*o.start, 0, 0, "--start must be a solution of this problem, got: " + why);
    }
  }
  std::unique_ptr<Solver> solver;
  try {
    solver = makeSolver(o.algo, params, context);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  }
  const bool showProgress = o.progress || ::isatty(STDERR_FILENO);
  ProgressFn show;
  attachElReporting(*solver, p.team, showProgress);
  if (showProgress && o.algo != "el") show = progressLines(p.team);
  // The last improvement reported, kept for the case where memory runs out.
  BestSoFar lastBest;
  const ProgressFn progress = [&](const ProgressEvent& e) {
    lastBest.record(e);
    if (show) show(e);
  };
  SolveResult result;
  {
    const StopOnSignal signals;
    Termination termination;
    termination.timeLimit(std::max(0.0, o.timeLimit - sinceStart.elapsed() - writeReserve(p, o.timeLimit)))
        .cancelOn(signals.flag())
        .memoryLimit(memoryLimitBytes(o.memoryLimitMb));
    try {
      result = solver->solve(p, termination, progress);
    } catch (const std::bad_alloc&) {
      result = lastBest.result(p, termination);
      fmt::print(stderr,
                 "error: out of memory during --algo {} after {:.2f} s; writing the best solution found before it "
                 "(set a lower --memory-limit to stop in time)\n",
                 o.algo, termination.elapsed());
    }
  }

  const ValidationReport check = validate(p, result.solution);
  if (!check.valid()) {
    fmt::print(stderr, "error: internal: {} produced an invalid solution ({})\n", o.algo,
               check.violations.front().message);
    return kFailure;
  }
  nlohmann::json stats = result.stats.toJson();
  stats["status"] = std::string(statusName(result.status));
  if (!chunkRepo.empty()) stats["chunk_use"] = recordChunkUse(chunkRepo, p, result.solution);
  writeSolutionFile(o.out, p, result.solution, o.algo, stats);
  fmt::print("{}: {}, {}\n", o.algo, statusName(result.status), figuresLine(p.team, result.figures));
  for (const auto& gap : result.stats.extra.value("uncovered", nlohmann::json::array())) {
    std::string robots;
    for (const auto& r : gap["robots"]) robots += (robots.empty() ? "" : " ") + r.get<std::string>();
    std::string types;
    for (const auto& t : gap["missing_types"]) types += (types.empty() ? "" : ", ") + t.get<std::string>();
    fmt::print(stderr, "warning: no chunk gives robot type {} ({}) {}: those robots are not assigned\n",
               gap["robot_type"].get<std::string>(), robots, types);
  }
  fmt::print("{}\n", solver->summary(result));
  reportUnserved(p, result);
  std::fflush(stdout);
  if (!o.dot.empty()) {
    writeFileAtomically(o.dot, solutionToDot(p, result.solution));
    if (!renderDot(o.dot, svgBeside(o.dot))) fmt::print(stderr, "graphviz 'dot' not available: wrote {} only\n", o.dot);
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
  app->add_option("--dot", o->dot, "Also draw the solution (DOT, and SVG beside it when graphviz is installed)");
  app->add_option("--time-limit", o->timeLimit, "Seconds; the best solution so far is returned when it runs out")
      ->check(nonNegativeFinite())
      ->capture_default_str();
  app->add_option("--trials", o->trials,
                  "Orderings to evaluate (CA: default all n!; RA, ERA: default 10000; ECA: default all robot-type "
                  "orderings; sensors: CA's orderings per sensor set, default 50)")
      ->check(nonNegativeInteger());
  app->add_option("--seed", o->seed, "Random seed (RA, EL, ERA, sensors; default 1)")->check(nonNegativeInteger());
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
  addElOptions(app, o->el);
  app->footer(
      "Ctrl-C stops the search and writes the best solution found so far. A search that finds none "
      "writes the empty solution and exits 0.");
  return {app, [o] { return runSolve(*o); }};
}

}  // namespace sbcorla::cli
