// The solve request (solve.hpp) through the service layer: what `sbcorla solve` does around
// a search, without the files.

#include "solve.hpp"

#include <cmath>
#include <filesystem>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/service/solve_request.hpp"

namespace sbcorla::python {

namespace {

/// "trials, seed, ...": the keys `entry` takes.
std::string keysOf(const SolverEntry& entry) {
  std::string keys;
  for (const ParamInfo& k : entry.parameters) keys += (keys.empty() ? "" : ", ") + k.key;
  return keys;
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
  const auto started = Termination::Clock::now();  // the time limit counts from here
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
  if (!request.params.is_object())
    throw std::invalid_argument("params must be a dict of the algorithm's parameters, got " + request.params.dump());

  service::SolveRequest s;
  s.problem = p;
  s.algorithm = request.algorithm;
  s.parameters = request.params;
  s.started = started;
  // The command's own options (--seed, --trials) as the registry keys they set.
  const auto set = [&](std::string_view option, const std::string& key, const nlohmann::json& value) {
    if (!entry->accepts(key))
      throw std::invalid_argument(fmt::format("{}: algo {} has no parameter '{}' (it has: {})", option,
                                              request.algorithm, key, keysOf(*entry)));
    if (s.parameters.contains(key) && s.parameters[key] != value)
      throw std::invalid_argument(fmt::format("{} given twice: as {}={} and in params as '{}': {}", option, option,
                                              value.dump(), key, s.parameters[key].dump()));
    s.parameters[key] = value;
  };
  if (request.seed) set("seed", "seed", *request.seed);
  if (request.trials) set("trials", "trials", *request.trials);
  if (request.start && request.startFile) throw std::invalid_argument("start: give a solution or a file, not both");
  std::optional<TemporaryStartFile> startCopy;
  if (request.startFile) {
    if (!entry->can.startable)
      throw std::invalid_argument(
          fmt::format("start: algo {} has no parameter 'start' (it has: {})", request.algorithm, keysOf(*entry)));
    s.startFile = *request.startFile;
  } else if (request.start) {
    if (!entry->can.startable)
      throw std::invalid_argument(
          fmt::format("start: algo {} has no parameter 'start' (it has: {})", request.algorithm, keysOf(*entry)));
    if (const ValidationReport r = validate(p, *request.start); !r.valid())
      throw std::invalid_argument("start must be a valid solution, got: " + r.violations.front().message);
    s.startFile = startCopy.emplace(p, *request.start).path();
  }
  s.repository = request.repository;
  s.store = request.store;
  s.timeLimitSeconds = request.timeLimit;
  s.memoryLimitMb = request.memoryLimitMb;
  s.cancel = request.cancel;
  if (request.progress)
    s.progress = [&request](const ProgressEvent& e) {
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
  SolveReply reply;
  reply.algorithm = request.algorithm;
  std::mutex warningsMutex;
  s.hooks.warning = [&](const std::string& m) {
    const std::lock_guard lock(warningsMutex);
    reply.warnings.push_back(m);
  };

  service::SolveJob job(std::move(s));  // RequestError is a std::invalid_argument
  reply.warnings.insert(reply.warnings.begin(), job.warnings().begin(), job.warnings().end());
  service::SolveOutcome outcome = job.run();
  reply.result = std::move(outcome.result);
  reply.stats = std::move(outcome.stats);
  reply.summary = std::move(outcome.summary);
  reply.outOfMemory = outcome.outOfMemory.has_value();
  for (std::string& w : outcome.warnings) reply.warnings.push_back(std::move(w));
  return reply;
}

}  // namespace sbcorla::python
