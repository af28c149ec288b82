// sbcorla solve: run one search and write the solution file (spec section 4).

#include <unistd.h>

#include <atomic>
#include <csignal>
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
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/io/dot_export.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/registry.hpp"
#include "sbcorla/util/atomic_file.hpp"

namespace sbcorla::cli {

namespace {

std::atomic<bool> gCancel{false};
extern "C" void onInterrupt(int) { gCancel.store(true); }

struct SolveOptionsCli {
  std::string team, task, algo = "hybrid", out, dot;
  std::optional<std::string> repo, start;
  std::optional<double> gap;
  double timeLimit = 10;
  std::optional<std::uint64_t> trials, seed;
  std::optional<int> maxLocalNodes;
  std::vector<std::string> settings;  // --set key=value
  bool progress = false;
  ElOptions el;
};

std::string figuresLine(const Team& team, const SolutionFigures& f) {
  return fmt::format("{} of {} robots assigned, cost {:.10g}, success probability {:.6g}", f.assigned.size(),
                     team.robotCount(), f.cost, f.successProbability);
}

int runSolve(const SolveOptionsCli& o) {
  const Problem input = readProblem(o.team, o.task.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.task));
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
  const Problem p = withLimits(input, o.el.maxSubteam, o.el.maxHelp);
  nlohmann::json params = nlohmann::json::object();
  const SolverEntry* entry = nullptr;
  for (const auto& e : solverRegistry())
    if (e.name == o.algo) entry = &e;
  if (!entry) {
    std::string names;
    for (const auto& e : solverRegistry()) names += (names.empty() ? "" : ", ") + std::string(e.name);
    fmt::print(stderr, "error: --algo must be one of {}, got '{}'\n", names, o.algo);
    return kBadInput;
  }
  auto accepts = [&](std::string_view k) {
    return std::find(entry->parameters.begin(), entry->parameters.end(), k) != entry->parameters.end();
  };
  for (const auto& [flag, given, key] : {std::tuple{"--gap", o.gap.has_value(), "gap"},
                                         std::tuple{"--start", o.start.has_value(), "start"}})
    if (given && !accepts(key)) {
      fmt::print(stderr, "error: {} applies to --algo {} only (got --algo {})\n", flag,
                 std::string_view(key) == "gap" ? "exact and hybrid" : "exact, hybrid and sensors", o.algo);
      return kBadInput;
    }
  if (o.gap) params["gap"] = *o.gap;
  if (o.start) params["start"] = *o.start;
  if (o.trials && accepts("trials")) params["trials"] = *o.trials;
  if (o.seed && accepts("seed")) params["seed"] = *o.seed;
  if (o.maxLocalNodes && accepts("max_local_nodes")) params["max_local_nodes"] = *o.maxLocalNodes;
  if (o.algo == "el") {
    params = toJson(o.el.params);
    if (o.seed) params["seed"] = *o.seed;
  }
  for (const std::string& setting : o.settings) {
    const auto eq = setting.find('=');
    const std::string key = setting.substr(0, eq);
    if (eq == std::string::npos || key.empty()) {
      fmt::print(stderr, "error: --set expects KEY=VALUE, got '{}'\n", setting);
      return kBadInput;
    }
    if (!accepts(key)) {
      std::string keys;
      for (const auto& k : entry->parameters) keys += (keys.empty() ? "" : ", ") + std::string(k);
      fmt::print(stderr, "error: --set {}: --algo {} has no parameter '{}' (it has: {})\n", setting, o.algo, key, keys);
      return kBadInput;
    }
    const std::string value = setting.substr(eq + 1);
    const nlohmann::json number = nlohmann::json::parse(value, nullptr, false);
    params[key] = number.is_number() ? number : nlohmann::json(value);
  }
  if (accepts("repo") && (o.repo || o.algo != "hybrid")) {
    const std::string repo = o.repo.value_or("scs.db");
    if (!std::filesystem::exists(repo) && o.algo == "eca2") {
      fmt::print(stderr, "warning: --repo {}: no such repository; ECA v.2 serves every robot from schemas\n", repo);
    } else if (!std::filesystem::exists(repo)) {
      fmt::print(stderr, "error: --repo {}: no such repository (learn chunks first: sbcorla learn --repo {})\n", repo,
                 repo);
      return kBadInput;
    }
    params["repo"] = repo;
  }
  std::unique_ptr<Solver> solver;
  try {
    solver = makeSolver(o.algo, params);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  }
  Termination termination;
  termination.timeLimit(o.timeLimit).cancelOn(&gCancel);
  std::signal(SIGINT, onInterrupt);
  const bool showProgress = o.progress || ::isatty(STDERR_FILENO);
  ProgressFn progress;
  attachElReporting(*solver, p.team, showProgress);
  if (showProgress && o.algo != "el")
    progress = [&](const ProgressEvent& e) {
      if (!e.source.empty())
        fmt::print(stderr, "[{:8.2f} s] {}: {}\n", e.elapsedSeconds, e.source,
                   e.best ? figuresLine(p.team, *e.best) : std::string("none yet"));
      else
        fmt::print(stderr, "[{:8.2f} s] {} orderings, best: {}\n", e.elapsedSeconds, e.iterations,
                   e.best ? figuresLine(p.team, *e.best) : std::string("none yet"));
    };
  SolveResult result = solver->solve(p, termination, progress);
  std::signal(SIGINT, SIG_DFL);

  const ValidationReport check = validate(p, result.solution);
  if (!check.valid()) {
    fmt::print(stderr, "error: internal: {} produced an invalid solution ({})\n", o.algo,
               check.violations.front().message);
    return kFailure;
  }
  nlohmann::json stats = result.stats.toJson();
  stats["status"] = std::string(statusName(result.status));
  writeSolutionFile(o.out, p, result.solution, o.algo, stats);
  fmt::print("{}: {}, {}\n", o.algo, statusName(result.status), figuresLine(p.team, result.figures));
  const std::string first = result.stats.firstSolutionSeconds >= 0
                                ? fmt::format("{:.4f} s", result.stats.firstSolutionSeconds)
                                : std::string("none");
  for (const auto& gap : result.stats.extra.value("uncovered", nlohmann::json::array())) {
    std::string robots;
    for (const auto& r : gap["robots"]) robots += (robots.empty() ? "" : " ") + r.get<std::string>();
    std::string types;
    for (const auto& t : gap["missing_types"]) types += (types.empty() ? "" : ", ") + t.get<std::string>();
    fmt::print(stderr, "warning: no chunk gives robot type {} ({}) {}: those robots are not assigned\n",
               gap["robot_type"].get<std::string>(), robots, types);
  }
  if (o.algo == "hybrid") {
    std::string members;
    for (const auto& [name, m] : result.stats.extra["members"].items())
      members += fmt::format("{}{} {} ({} assigned, cost {:.10g})", members.empty() ? "" : "; ", name,
                             m["status"].get<std::string>(), m["assigned"].get<std::size_t>(), m["cost"].get<double>());
    const auto& x = result.stats.extra;
    const std::string bound = x.contains("cost_lower_bound")
                                  ? fmt::format(", cost bound {:.10g}, gap {:.4g}%", x["cost_lower_bound"].get<double>(),
                                                100 * x.value("gap", 1.0))
                                  : std::string();
    fmt::print("best from {} (first solution {}, {:.3f} s in all{}); members: {}\n",
               x.value("best_from", std::string("none")), first, result.stats.elapsedSeconds, bound, members);
  } else if (o.algo == "eca2")
    fmt::print("first solution {}, {:.4f} s in all; best from {}: {} robots served by chunks, {} from schemas\n",
               first, result.stats.elapsedSeconds, result.stats.extra.value("best_from", std::string("none")),
               result.stats.extra.value("chunk_assigned", 0), result.stats.extra.value("schema_assigned", 0));
  else if (o.algo == "eca" || o.algo == "era")
    fmt::print("first solution {}, {} orderings in {:.4f} s ({}), {} relevant chunks of {} ({} with changed "
               "definitions), {} second-level chunks\n",
               first, result.stats.iterations, result.stats.elapsedSeconds, stats["stopped_by"].get<std::string>(),
               result.stats.extra.value("chunks_relevant", 0), result.stats.extra.value("chunks_offered", 0),
               result.stats.extra.value("chunks_rejected_definitions", 0),
               result.stats.extra.value("second_level_chunks", 0));
  else if (o.algo == "exact") {
    const auto& x = result.stats.extra;
    const auto& lower = x["cost_lower_bound"];
    fmt::print("{}; first solution {}, best at {:.3f} s, {:.3f} s in all; cost bound {}, gap {:.4g}%; {} flows "
               "({} enumeration, {:.3f} s), model {} columns x {} rows\n",
               x.value("proven_optimal", false) ? "proven optimal" : "optimality not proven", first,
               result.stats.bestSolutionSeconds, result.stats.elapsedSeconds,
               lower.is_number() ? fmt::format("{:.10g}", lower.get<double>()) : std::string("unknown"),
               100 * x.value("gap", 1.0), x.value("flows", 0), x.value("enumeration_complete", false) ? "complete" : "incomplete",
               x.value("enumeration_s", 0.0), x.value("columns", 0), x.value("rows", 0));
  } else if (o.algo == "sensors")
    fmt::print("first solution {}, best at {:.3f} s, {} sensor sets and {} kicks in {:.3f} s ({})\n", first,
               result.stats.bestSolutionSeconds, result.stats.iterations, result.stats.extra.value("kicks", 0),
               result.stats.elapsedSeconds, stats["stopped_by"].get<std::string>());
  else if (o.algo == "el")
    fmt::print("first solution {}, {} generations in {:.3f} s (stopped: {}), best fitness {:.4f}\n", first,
               result.stats.extra.value("generations", 0), result.stats.elapsedSeconds,
               result.stats.extra.value("stop", std::string("?")), result.stats.extra.value("best_fitness", 0.0));
  else
    fmt::print("first solution {}, {} orderings in {:.3f} s ({}), {} potential solutions\n", first,
               result.stats.iterations, result.stats.elapsedSeconds, stats["stopped_by"].get<std::string>(),
               result.stats.extra.value("potential_solutions", 0));
  std::fflush(stdout);
  if (!o.dot.empty()) {
    writeFileAtomically(o.dot, solutionToDot(p, result.solution));
    std::filesystem::path svg(o.dot);
    svg.replace_extension(".svg");
    if (!renderDot(o.dot, svg)) fmt::print(stderr, "graphviz 'dot' not available: wrote {} only\n", o.dot);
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
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--trials", o->trials,
                  "Orderings to evaluate (CA: default all n!; RA, ERA: default 10000; ECA: default all robot-type "
                  "orderings; sensors: CA's orderings per sensor set, default 50)");
  app->add_option("--seed", o->seed, "Random seed (RA, EL, ERA, sensors; default 1)");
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
                  "--set max_placed=2000000 for exact");
  app->add_option("--max-local-nodes", o->maxLocalNodes, "Bound on a robot's own nodes per potential solution (8)");
  app->add_flag("--progress", o->progress, "Show progress on stderr (default: only when stderr is a terminal)");
  addElOptions(app, o->el);
  app->footer("Ctrl-C stops the search and writes the best solution found so far. A search that finds none "
              "writes the empty solution and exits 0.");
  return {app, [o] { return runSolve(*o); }};
}

}  // namespace sbcorla::cli
