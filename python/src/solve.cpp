// The solve request (solve.hpp): what `sbcorla solve` does around a search
// (apps/cli/cmd_solve.cpp), without the files. The service layer replaces this body.

#include "solve.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "run_guard.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"

namespace sbcorla::python {

namespace {

/// Seconds kept from the search for validating and converting the answer: as the
/// command's write reserve (cmd_solve.cpp), about 0.15 ms per robot, at most 2% of the limit.
double answerReserve(const Problem& p, double timeLimit) {
  constexpr double kSecondsPerRobot = 1.5e-4;
  constexpr double kMostOfTheLimit = 0.02;
  return std::min(kSecondsPerRobot * static_cast<double>(p.team.robotCount()), kMostOfTheLimit * timeLimit);
}

/// "trials, seed, ...": the keys `entry` takes.
std::string keysOf(const SolverEntry& entry) {
  std::string keys;
  for (const ParamInfo& k : entry.parameters) keys += (keys.empty() ? "" : ", ") + k.key;
  return keys;
}

/// The repository `entry` reads by default ("" when none).
std::string defaultRepository(const SolverEntry& entry) {
  for (const ParamInfo& p : entry.parameters)
    if (p.key == "repo") {
      const nlohmann::json value = nlohmann::json::parse(p.defaultValue, nullptr, false);
      return value.is_string() ? value.get<std::string>() : std::string();
    }
  return {};
}

/// A start given as a solution, written where the solvers read starts from (a file);
/// removed when the request ends.
class TemporaryStartFile {
 public:
  TemporaryStartFile(const Problem& problem, const TeamSolution& start) {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            fmt::format("sbcorla-start-{:016x}.json", device() * 65536ULL + device());
    writeSolutionFile(path_, problem, start, "start");
  }
  ~TemporaryStartFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TemporaryStartFile(const TemporaryStartFile&) = delete;
  TemporaryStartFile& operator=(const TemporaryStartFile&) = delete;
  [[nodiscard]] std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace

SolveReply runSolveRequest(const SolveRequest& request) {
  const Termination sinceStart;  // the time limit counts from here, as the command's from its start
  if (!request.problem) throw std::invalid_argument("solve: no problem given");
  const Problem& p = *request.problem;
  const SolverEntry* entry = findSolver(request.algorithm);
  if (!entry)
    throw std::invalid_argument(fmt::format("algo must be one of {}, got '{}'", solverNames(), request.algorithm));
  if (request.timeLimit && !(std::isfinite(*request.timeLimit) && *request.timeLimit >= 0))
    throw std::invalid_argument(
        fmt::format("time_limit must be a finite number >= 0 (seconds), got {}", numberText(*request.timeLimit)));
  if (request.memoryLimitMb && !(std::isfinite(*request.memoryLimitMb) && *request.memoryLimitMb > 0))
    throw std::invalid_argument(
        fmt::format("memory_limit_mb must be a finite number > 0, got {}", numberText(*request.memoryLimitMb)));
  if (entry->needsRepository)
    throw std::invalid_argument(fmt::format(
        "algo {} needs a chunk repository, which the Python module does not open yet (use `sbcorla solve --repo`)",
        request.algorithm));
  if (!request.params.is_object())
    throw std::invalid_argument("params must be a dict of the algorithm's parameters, got " + request.params.dump());
  if (request.params.contains("repo"))
    throw std::invalid_argument("params: 'repo': chunk repositories are not available from the Python module yet");

  nlohmann::json params = request.params;
  // A search that may read a repository gets the default one when it is missing, as with
  // the command (ECA v.2 without chunks); an existing one is not read yet: its chunk uses
  // would not be recorded as the command records them.
  std::vector<std::string> notes;
  if (entry->accepts("repo")) {
    const std::string repo = defaultRepository(*entry);
    if (!repo.empty() && std::filesystem::exists(repo))
      throw std::invalid_argument(fmt::format(
          "algo {} would read the chunk repository '{}' (its default, in the working directory), which the Python "
          "module does not open yet; use `sbcorla solve --repo` or run elsewhere",
          request.algorithm, repo));
    if (!repo.empty())
      notes.push_back(fmt::format("{}: no such repository; {} runs without chunks", repo, request.algorithm));
  }
  // The command's own options (--seed, --trials, --start) as the registry keys they set.
  const auto require = [&](std::string_view option, const std::string& key) {
    if (!entry->accepts(key))
      throw std::invalid_argument(fmt::format("{}: algo {} has no parameter '{}' (it has: {})", option,
                                              request.algorithm, key, keysOf(*entry)));
  };
  const auto set = [&](std::string_view option, const std::string& key, const nlohmann::json& value) {
    require(option, key);
    if (params.contains(key) && params[key] != value)
      throw std::invalid_argument(fmt::format("{} given twice: as {}={} and in params as '{}': {}", option, option,
                                              value.dump(), key, params[key].dump()));
    params[key] = value;
  };
  if (request.seed) set("seed", "seed", *request.seed);
  if (request.trials) set("trials", "trials", *request.trials);
  if (request.start && request.startFile) throw std::invalid_argument("start: give a solution or a file, not both");
  std::optional<TemporaryStartFile> startCopy;
  if (request.startFile) {
    const std::string& file = *request.startFile;
    try {
      const TeamSolution start = readStartSolution(p, file);
      if (const ValidationReport r = validate(p, start); !r.valid())
        throw InputError(file, 0, 0, "start must be a valid solution, got: " + r.violations.front().message);
    } catch (const std::invalid_argument& e) {
      std::string why = e.what();
      if (why.starts_with(file + ": ")) why.erase(0, file.size() + 2);
      throw InputError(file, 0, 0, "start must be a solution of this problem, got: " + why);
    }
    set("start", "start", file);
  } else if (request.start) {
    if (const ValidationReport r = validate(p, *request.start); !r.valid())
      throw std::invalid_argument("start must be a valid solution, got: " + r.violations.front().message);
    require("start", "start");  // before the file is written
    set("start", "start", startCopy.emplace(p, *request.start).path());
  }

  std::unique_ptr<Solver> solver = makeSolver(request.algorithm, params);  // the registry's messages
  SolveReply reply;
  reply.algorithm = request.algorithm;
  reply.warnings = std::move(notes);
  std::mutex warningsMutex;
  if (auto* el = dynamic_cast<ElSolver*>(&solver->underlying()))
    el->onWarning([&](const std::string& m) {
      const std::lock_guard lock(warningsMutex);
      reply.warnings.push_back(m);
    });
  cli::BestSoFar lastBest;  // the last improvement reported, for the case where memory runs out
  const ProgressFn progress = [&](const ProgressEvent& e) {
    lastBest.record(e);
    if (!request.progress) return;
    ProgressUpdate u;
    u.elapsedSeconds = e.elapsedSeconds;
    u.source = std::string(e.source);
    u.iterations = e.iterations;
    u.improved = e.improved;
    if (e.best) {
      u.assigned = e.best->assigned.size();
      u.cost = e.best->cost;
    }
    request.progress(u);
  };

  // One termination per cancellation flag, each a child of the one before (a Termination
  // watches one flag); the search gets the last.
  std::deque<Termination> chain(1);
  Termination& root = chain.front();
  if (request.timeLimit)
    root.timeLimit(std::max(0.0, *request.timeLimit - sinceStart.elapsed() - answerReserve(p, *request.timeLimit)));
  root.memoryLimit(cli::memoryLimitBytes(request.memoryLimitMb));
  for (std::size_t i = 0; i < request.cancel.size(); ++i) {
    if (i > 0) chain.push_back(chain.back().child());
    chain.back().cancelOn(request.cancel[i]);
  }
  const Termination& termination = chain.back();
  try {
    reply.result = solver->solve(p, termination, progress);
  } catch (const std::bad_alloc&) {
    reply.result = lastBest.result(p, termination);
    reply.outOfMemory = true;
  }

  if (const ValidationReport check = validate(p, reply.result.solution); !check.valid())
    throw std::logic_error(fmt::format("internal: {} produced an invalid solution ({})", request.algorithm,
                                       check.violations.front().message));
  reply.stats = reply.result.stats.toJson();
  reply.stats["status"] = std::string(statusName(reply.result.status));
  reply.summary = solver->summary(reply.result);
  return reply;
}

}  // namespace sbcorla::python
