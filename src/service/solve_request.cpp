#include "sbcorla/service/solve_request.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <filesystem>
#include <mutex>
#include <new>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sbcorla/chunks/chunk_use.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/util/memory.hpp"

namespace sbcorla::service {

namespace {

/// Seconds kept from the search for validating and writing the solution and for the
/// process to end: about 25 us per robot since the file is written without a document
/// tree (B at 10,000 robots: validation 27 ms, text 50 ms, write and fsync 50 ms, exit
/// 30-50 ms), at most 5% of the time limit.
/// Counting the plan's chunk uses harvests it first: about 20 us per robot more (B at
/// 10,000 robots: 0.2 s).
double writeReserve(const Problem& p, double timeLimit, bool countsChunkUse) {
  constexpr double kSecondsPerRobot = 2.5e-5;
  constexpr double kHarvestSecondsPerRobot = 2e-5;
  constexpr double kMostOfTheLimit = 0.05;
  const double perRobot = kSecondsPerRobot + (countsChunkUse ? kHarvestSecondsPerRobot : 0.0);
  return std::min(perRobot * static_cast<double>(p.team.robotCount()), kMostOfTheLimit * timeLimit);
}

/// The last improvement a search reported through its progress events (thread-safe), kept
/// for the case where memory runs out anyway (std::bad_alloc).
class BestSoFar {
 public:
  void record(const ProgressEvent& event) {
    if (!event.improved || !event.solution) return;
    const std::lock_guard lock(mutex_);
    solution_ = *event.solution;
  }
  /// A result holding it (Feasible, stopped by the memory limit), or the empty solution.
  SolveResult result(const Problem& problem, const Termination& termination) const {
    const std::lock_guard lock(mutex_);
    SolveResult r;
    if (solution_) r.solution = *solution_;
    r.figures = computeFigures(problem, r.solution);
    r.status = r.figures.assigned.empty() ? SolveStatus::Timeout : SolveStatus::Feasible;
    r.stats.elapsedSeconds = termination.elapsed();
    r.stats.stoppedBy = StopReason::MemoryLimit;
    return r;
  }

 private:
  mutable std::mutex mutex_;
  std::optional<TeamSolution> solution_;
};

/// Which robots the solution leaves unserved, and what limited the search ("" when none).
std::string unservedText(const Problem& p, const SolveResult& result) {
  const std::size_t n = p.team.robotCount(), served = result.figures.assigned.size();
  if (served == n) return {};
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
  return fmt::format("{} of {} robots not served ({}): {}", n - served, n, names, limit);
}

}  // namespace

std::uint64_t memoryLimitBytes(const std::optional<double>& megabytes) {
  if (megabytes) return static_cast<std::uint64_t>(*megabytes * 1024.0 * 1024.0);
  return static_cast<std::uint64_t>(kDefaultMemoryShare * static_cast<double>(physicalMemoryBytes()));
}

SolveJob::SolveJob(SolveRequest request) : request_(std::move(request)) {
  entry_ = findSolver(request_.algorithm);
  if (!entry_)
    throw RequestError(fmt::format("unknown algorithm '{}' (available: {})", request_.algorithm, solverNames()));
  const SolveRequest& r = request_;
  nlohmann::json params = r.parameters.is_null() ? nlohmann::json::object() : r.parameters;
  SolverContext context;
  if ((r.store || !r.repository.empty()) && entry_->store == StoreUse::None)
    throw RequestError(fmt::format("--algo {} reads no repository", entry_->name));
  if (!r.store && r.repository.empty() && entry_->store == StoreUse::Requires)
    throw RequestError(
        fmt::format("--algo {} needs a chunk repository (learn chunks first: sbcorla learn --repo R)", entry_->name));
  context.store = r.store;
  if (r.islands && !entry_->accepts("islands")) {
    std::vector<std::string> spread;  // the algorithms that can
    for (const SolverEntry& e : solverRegistry())
      if (e.accepts("islands")) spread.push_back(e.name);
    throw RequestError(
        fmt::format("--algo {} cannot be spread over MPI ranks (--algo {} can, with --islands); run it without mpirun",
                    entry_->name, fmt::join(spread, ", ")));
  }
  context.islands = r.islands;
  if (!context.store && !r.repository.empty()) {
    const std::string shown = redactedLocation(r.repository);
    bool exists = false;
    try {
      exists = storeExists(r.repository);
    } catch (const std::invalid_argument& e) {
      throw RequestError(e.what());
    }
    if (!exists) {
      if (entry_->store == StoreUse::Requires)
        throw RequestError(
            fmt::format("{}: --repo: no such repository (learn chunks first: sbcorla learn --repo {})", shown, shown));
      warnings_.push_back(fmt::format("{}: --repo: no such repository; {} runs without chunks", shown, entry_->name));
    } else {
      try {  // its schema checked before the search, which only reads
        context.store = openStore(r.repository, StoreAccess::ReadOnly, r.storeOptions);
      } catch (const std::runtime_error& e) {
        throw InputError(shown, 0, 0, std::string("--repo: cannot use the repository: ") + e.what());
      }
    }
  }
  // The location as given, when there is one: the store's own hides a password.
  if (context.store && entry_->can.recordsChunkUse)
    chunkRepository_ = r.repository.empty() ? r.store->location() : r.repository;
  if (!r.startFile.empty()) {
    if (!entry_->can.startable) throw RequestError(fmt::format("--algo {} takes no start solution", entry_->name));
    try {
      const TeamSolution start = readStartSolution(r.problem, r.startFile);
      if (const ValidationReport report = validate(r.problem, start); !report.valid())
        throw InputError(r.startFile, 0, 0,
                         "--start must be a valid solution, got: " + report.violations.front().message);
    } catch (const std::invalid_argument& e) {
      std::string why = e.what();
      if (why.starts_with(r.startFile + ": ")) why.erase(0, r.startFile.size() + 2);
      throw InputError(r.startFile, 0, 0, "--start must be a solution of this problem, got: " + why);
    }
    params["start"] = r.startFile;
  }
  try {
    solver_ = makeSolver(entry_->name, params, context);
  } catch (const std::invalid_argument& e) {
    throw RequestError(e.what());
  }
  solver_->setHooks(r.hooks);
}

SolveJob::~SolveJob() = default;
SolveJob::SolveJob(SolveJob&&) noexcept = default;

SolveOutcome SolveJob::run() {
  // What reading the input freed (a YAML tree: 300 MB at 10,000 robots of application C)
  // goes back to the system first, so that the memory limit measures the search.
  releaseFreedMemory();
  const SolveRequest& r = request_;
  const Problem& p = r.problem;
  SolveOutcome out;
  BestSoFar lastBest;
  const ProgressFn progress = [&](const ProgressEvent& e) {
    lastBest.record(e);
    if (r.progress) r.progress(e);
  };
  {
    const double spent = std::chrono::duration<double>(Termination::Clock::now() - r.started).count();
    // A termination watches one flag: one per flag, each the child of the one before; the
    // search gets the last.
    std::deque<Termination> chain(1);
    if (r.timeLimitSeconds) {
      const double reserve = r.reserveForWriting
                                 ? writeReserve(p, *r.timeLimitSeconds, !chunkRepository_.empty() && r.countChunkUse)
                                 : 0.0;
      chain.front().timeLimit(std::max(0.0, *r.timeLimitSeconds - spent - reserve));
    }
    for (std::size_t i = 0; i < r.cancel.size(); ++i) {
      if (i > 0) chain.push_back(chain.back().child());
      chain.back().cancelOn(r.cancel[i]);
    }
    Termination& termination = chain.back();
    termination.memoryLimit(memoryLimitBytes(r.memoryLimitMb));
    try {
      out.result = solver_->solve(p, termination, progress);
    } catch (const std::bad_alloc&) {
      out.result = lastBest.result(p, termination);
      out.outOfMemory = fmt::format(
          "out of memory during --algo {} after {:.2f} s; writing the best solution found before it (set a lower "
          "--memory-limit to stop in time)",
          entry_->name, termination.elapsed());
    }
  }
  ValidationReport check = validate(p, out.result.solution);
  if (!check.valid())
    throw std::logic_error(
        fmt::format("internal: {} produced an invalid solution ({})", entry_->name, check.violations.front().message));
  out.result.figures = std::move(check.figures);  // the validator's, which the file reports
  const SolveResult& result = out.result;
  out.stats = result.stats.toJson();
  out.stats["status"] = std::string(statusName(result.status));
  // A cancelled run (a signal, the server's cancel) ends at once: the uses are not harvested
  // and counted then (0.2 s at 10,000 robots, the whole of what a signal may take).
  const bool cancelled = std::any_of(r.cancel.begin(), r.cancel.end(),
                                     [](const std::atomic<bool>* f) { return f != nullptr && f->load(); });
  if (!chunkRepository_.empty() && r.countChunkUse && cancelled)
    out.stats["chunk_use"] = {{"recorded", false}, {"why", "the run was cancelled; uses not counted"}};
  else if (!chunkRepository_.empty() && r.countChunkUse)
    out.stats["chunk_use"] = recordChunkUse(chunkRepository_, p, result.solution, r.storeOptions);
  out.summary = solver_->summary(result);
  for (const UncoveredRobots& gap : result.stats.uncovered)
    out.warnings.push_back(fmt::format("no chunk gives robot type {} ({}) {}: those robots are not assigned",
                                       gap.robotType, fmt::join(gap.robots, " "), fmt::join(gap.missingTypes, ", ")));
  for (const std::string& phase : result.stats.skipped)
    out.warnings.push_back(
        fmt::format("skipped {} (its estimate at {} robots does not fit the limits)", phase, p.team.robotCount()));
  out.unserved = unservedText(p, result);
  return out;
}

SolveOutcome solve(SolveRequest request) { return SolveJob(std::move(request)).run(); }

}  // namespace sbcorla::service
