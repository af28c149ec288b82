#include "sbcorla/server/job_board.hpp"

#include <algorithm>
#include <charconv>
#include <exception>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/util/atomic_file.hpp"
#include "sbcorla/util/memory.hpp"

namespace sbcorla::server {

std::string_view jobStateName(JobState state) {
  switch (state) {
    case JobState::Queued: return "queued";
    case JobState::Running: return "running";
    case JobState::Done: return "done";
    case JobState::Cancelled: return "cancelled";
    case JobState::Failed: return "failed";
  }
  return "?";
}

namespace {

using Clock = Termination::Clock;

double secondsBetween(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

nlohmann::json orNull(double seconds) { return seconds < 0 ? nlohmann::json() : nlohmann::json(seconds); }

/// The next free job number after the results a previous server left in `dir` (jN.json), so
/// that no result of theirs is overwritten.
std::uint64_t firstFreeNumber(const std::filesystem::path& dir) {
  std::uint64_t next = 1;
  std::error_code ec;
  if (dir.empty() || !std::filesystem::is_directory(dir, ec)) return next;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 7 || name[0] != 'j' || !name.ends_with(".json")) continue;
    std::uint64_t n = 0;
    const char* end = name.data() + name.size() - 5;
    if (auto [p, e] = std::from_chars(name.data() + 1, end, n); e == std::errc() && p == end)
      next = std::max(next, n + 1);
  }
  return next;
}

/// Reports that are not improvements reach the stream at most this often.
constexpr double kReportInterval = 0.1;

}  // namespace

struct JobBoard::Job {
  std::string id;
  JobSpec spec;
  std::unique_ptr<service::SolveJob> solve;  // checked at submission, dropped once run
  JobState state = JobState::Queued;
  std::atomic<bool> cancel{false};
  std::shared_ptr<EventLog> log = std::make_shared<EventLog>();
  double submitted = 0, started = -1, ended = -1;
  double lastReport = -1;
  std::size_t assigned = 0;
  std::optional<double> cost;
  bool valid = false;
  std::string status, summary, unserved, error;
  std::vector<std::string> warnings;
  nlohmann::json stats;
  std::string solutionText;
};

JobBoard::JobBoard(JobBoardOptions options) : options_(std::move(options)) {
  options_.maxRunning = std::max<std::size_t>(options_.maxRunning, 1);
  next_ = firstFreeNumber(options_.resultsDir);
  for (std::size_t i = 0; i < options_.maxRunning; ++i) workers_.emplace_back([this] { work(); });
}

JobBoard::~JobBoard() {
  stop();
  workers_.clear();  // joins
}

nlohmann::json JobBoard::submit(JobSpec spec) {
  const auto refuseWhenFull = [this] {  // the mutex held
    if (stopping_) throw QueueFull("the server is stopping");
    if (queued_.size() >= options_.maxQueued)
      throw QueueFull(fmt::format("{} jobs are waiting already, the most the server queues", queued_.size()));
  };
  {
    const std::lock_guard lock(mutex_);
    refuseWhenFull();  // before building the solver; again below, when it is queued
  }
  service::SolveRequest request;
  request.problem = *spec.problem;
  request.algorithm = spec.algorithm;
  request.parameters = spec.parameters;
  request.repository = spec.repositoryLocation;
  request.timeLimitSeconds = spec.timeLimitSeconds;
  request.memoryLimitMb = spec.memoryLimitMb;
  auto job = std::make_shared<Job>();
  Job* raw = job.get();
  request.cancel = {&raw->cancel, &stopping_};
  request.hooks.warning = [this, raw](const std::string& message) {
    const std::lock_guard lock(mutex_);
    raw->warnings.push_back(message);
  };
  request.progress = [this, raw](const ProgressEvent& e) {
    nlohmann::json data;
    {
      const std::lock_guard lock(mutex_);
      if (e.best) {
        raw->assigned = e.best->assigned.size();
        raw->cost = e.best->cost;
      }
      if (!e.improved && raw->lastReport >= 0 && e.elapsedSeconds - raw->lastReport < kReportInterval) return;
      raw->lastReport = e.elapsedSeconds;
      data = {{"elapsed_s", e.elapsedSeconds},  {"iterations", e.iterations},
              {"improved", e.improved},         {"cost", raw->cost ? nlohmann::json(*raw->cost) : nlohmann::json()},
              {"assigned", raw->assigned},      {"robots", raw->spec.problem->team.robots().size()},
              {"source", std::string(e.source)}};
    }
    raw->log->append("progress", data.dump());
  };
  job->spec = std::move(spec);
  job->solve = std::make_unique<service::SolveJob>(std::move(request));  // throws for a bad request
  for (const std::string& w : job->solve->warnings()) job->warnings.push_back(w);
  nlohmann::json described;
  {
    const std::lock_guard lock(mutex_);
    refuseWhenFull();
    job->id = fmt::format("j{}", next_++);
    job->submitted = secondsBetween(born_, Clock::now());
    queued_.push_back(job);
    described = describeLocked(*job);
  }
  job->log->append("state", described.dump());
  wake_.notify_one();
  return described;
}

void JobBoard::work() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queued_.empty(); });
      if (stopping_ && queued_.empty()) return;
      job = queued_.front();
      queued_.pop_front();
      job->state = JobState::Running;
      job->started = secondsBetween(born_, Clock::now());
      running_.emplace(job->id, job);
      job->log->append("state", describeLocked(*job).dump());
    }
    run(*job);
    const std::lock_guard lock(mutex_);
    running_.erase(job->id);
    retire(job);
    wake_.notify_all();  // drain() waits for the running ones
  }
}

void JobBoard::run(Job& job) {
  std::string text, error;
  service::SolveOutcome outcome;
  bool ok = false;
  try {
    job.solve->restartClock(Clock::now());  // the limit counts from here, not from the queue
    outcome = job.solve->run();
    text = solutionToJson(*job.spec.problem, outcome.result.solution, job.spec.algorithm, outcome.stats).dump() + "\n";
    if (!options_.resultsDir.empty()) writeFileAtomically(options_.resultsDir / (job.id + ".json"), text);
    ok = true;
  } catch (const std::exception& e) {
    error = e.what();
  }
  job.solve.reset();  // its solver and store go now, not when the job is forgotten
  // A search frees what it built (models, populations) at its end; without this the allocator
  // keeps those pages, and a long-running server's size would follow its largest job ever.
  releaseFreedMemory();
  const std::lock_guard lock(mutex_);
  job.ended = secondsBetween(born_, Clock::now());
  if (!ok) {
    job.state = JobState::Failed;
    job.error = error;
    return;
  }
  job.state = job.cancel || stopping_ ? JobState::Cancelled : JobState::Done;
  const SolutionFigures& f = outcome.result.figures;
  job.assigned = f.assigned.size();
  job.cost = f.cost;
  job.valid = true;  // SolveJob::run validated it
  job.status = outcome.stats.value("status", "");
  job.stats = std::move(outcome.stats);
  job.summary = std::move(outcome.summary);
  job.unserved = std::move(outcome.unserved);
  for (std::string& w : outcome.warnings) job.warnings.push_back(std::move(w));
  if (outcome.outOfMemory) job.warnings.push_back(*outcome.outOfMemory);
  job.solutionText = std::move(text);
}

void JobBoard::retire(const std::shared_ptr<Job>& job) {
  if (job->ended < 0) job->ended = secondsBetween(born_, Clock::now());
  job->log->append("end", describeLocked(*job).dump());
  job->log->close();
  ended_.push_back(job);
  while (ended_.size() > options_.keepEnded) ended_.pop_front();
}

std::shared_ptr<JobBoard::Job> JobBoard::findLocked(const std::string& id) const {
  if (const auto it = running_.find(id); it != running_.end()) return it->second;
  for (const auto* group : {&queued_, &ended_})
    for (const auto& job : *group)
      if (job->id == id) return job;
  return nullptr;
}

nlohmann::json JobBoard::describeLocked(const Job& job) {
  nlohmann::json j = {{"id", job.id},
                      {"state", std::string(jobStateName(job.state))},
                      {"problem", job.spec.problemId},
                      {"algorithm", job.spec.algorithm},
                      {"time_limit", job.spec.timeLimitSeconds},
                      {"robots", job.spec.problem->team.robots().size()},
                      {"assigned", job.assigned},
                      {"cost", job.cost ? nlohmann::json(*job.cost) : nlohmann::json()},
                      {"warnings", job.warnings},
                      {"submitted_s", job.submitted},
                      {"started_s", orNull(job.started)},
                      {"ended_s", orNull(job.ended)}};
  if (!job.spec.repositoryName.empty()) j["repository"] = job.spec.repositoryName;
  if (job.ended >= 0) {
    j["valid"] = job.valid;
    if (!job.status.empty()) j["status"] = job.status;
    if (!job.summary.empty()) j["summary"] = job.summary;
    if (!job.unserved.empty()) j["unserved"] = job.unserved;
    if (!job.error.empty()) j["error"] = job.error;
    if (!job.stats.is_null()) j["stats"] = job.stats;
  }
  return j;
}

std::optional<nlohmann::json> JobBoard::describe(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  const auto job = findLocked(id);
  if (!job) return std::nullopt;
  return describeLocked(*job);
}

std::vector<nlohmann::json> JobBoard::list() const {
  const std::lock_guard lock(mutex_);
  std::vector<nlohmann::json> out;
  for (const auto& job : queued_) out.push_back(describeLocked(*job));
  std::vector<std::shared_ptr<Job>> running;
  for (const auto& [id, job] : running_) running.push_back(job);
  std::sort(running.begin(), running.end(), [](const auto& a, const auto& b) { return a->submitted < b->submitted; });
  for (const auto& job : running) out.push_back(describeLocked(*job));
  for (const auto& job : ended_) out.push_back(describeLocked(*job));
  return out;
}

std::shared_ptr<const EventLog> JobBoard::events(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  const auto job = findLocked(id);
  return job ? job->log : nullptr;
}

JobBoard::SolutionText JobBoard::solution(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  const auto job = findLocked(id);
  if (!job) return {};
  return {true, !job->solutionText.empty(), job->solutionText};
}

std::optional<nlohmann::json> JobBoard::cancel(const std::string& id) {
  const std::lock_guard lock(mutex_);
  const auto job = findLocked(id);
  if (!job) return std::nullopt;
  job->cancel = true;
  if (job->state == JobState::Queued) {
    queued_.erase(std::find(queued_.begin(), queued_.end(), job));
    job->state = JobState::Cancelled;
    job->solve.reset();
    retire(job);
  }
  return describeLocked(*job);
}

void JobBoard::stop() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
    while (!queued_.empty()) {
      const auto job = queued_.front();
      queued_.pop_front();
      job->cancel = true;
      job->state = JobState::Cancelled;
      job->solve.reset();
      retire(job);
    }
  }
  wake_.notify_all();
}

void JobBoard::drain() {
  stop();
  std::unique_lock lock(mutex_);
  wake_.wait(lock, [&] { return running_.empty(); });
}

JobBoard::Counts JobBoard::counts() const {
  const std::lock_guard lock(mutex_);
  return {queued_.size(), running_.size(), ended_.size(), options_.maxRunning};
}

}  // namespace sbcorla::server
