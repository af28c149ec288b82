#pragma once
/// @file job_board.hpp
/// @brief The server's solve jobs: each a checked service::SolveJob, run on one of a fixed
/// number of worker threads, the rest waiting in a bounded queue. Every job has its own
/// termination (its time limit counted from when it starts, its own cancel flag, and the
/// board's stop), its progress in an EventLog, and ends with the validated best solution its
/// search found (a cancelled running job too). The most recent ended jobs are kept.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/server/event_log.hpp"
#include "sbcorla/service/solve_request.hpp"

namespace sbcorla::server {

/// @brief The board's limits.
struct JobBoardOptions {
  std::size_t maxRunning = 2;   ///< jobs that run at once
  std::size_t maxQueued = 256;  ///< jobs that wait; beyond, submit throws QueueFull
  std::size_t keepEnded = 256;  ///< ended jobs kept for their results (the oldest go)
  /// Where each ended job's solution file is written, as ID.json ("": nowhere).
  std::filesystem::path resultsDir;
};

/// @brief The queue is full, or the board stopped: try again later (HTTP 503).
class QueueFull : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class JobState { Queued, Running, Done, Cancelled, Failed };
std::string_view jobStateName(JobState state);

/// @brief What to solve, as the server's request gave it.
struct JobSpec {
  std::string problemId;
  std::shared_ptr<const Problem> problem;
  std::string algorithm = "hybrid";
  nlohmann::json parameters = nlohmann::json::object();
  double timeLimitSeconds = 10;
  std::optional<double> memoryLimitMb;
  std::string repositoryName;      ///< as the request named it ("": none)
  std::string repositoryLocation;  ///< where it lives
};

class JobBoard {
 public:
  explicit JobBoard(JobBoardOptions options);
  /// @brief stop(), then waits for the workers.
  ~JobBoard();
  JobBoard(const JobBoard&) = delete;
  JobBoard& operator=(const JobBoard&) = delete;

  /// @brief Checks the spec (service::RequestError, InputError) and queues it; returns the
  /// job's description. Throws QueueFull when the queue is full or the board has stopped.
  nlohmann::json submit(JobSpec spec);
  /// @brief The job's state and figures (nullopt: no such job).
  [[nodiscard]] std::optional<nlohmann::json> describe(const std::string& id) const;
  /// @brief Every job held: queued, running, then ended, each group oldest first.
  [[nodiscard]] std::vector<nlohmann::json> list() const;
  /// @brief The job's progress (null: no such job).
  [[nodiscard]] std::shared_ptr<const EventLog> events(const std::string& id) const;

  /// @brief The solution of an ended job.
  struct SolutionText {
    bool found = false;  ///< the job exists
    bool ready = false;  ///< it ended with a solution
    std::string text;    ///< the solution file
  };
  [[nodiscard]] SolutionText solution(const std::string& id) const;

  /// @brief Cancels a job: a queued one ends at once without a solution, a running one stops
  /// its search and ends with its best. Returns its description (nullopt: no such job).
  std::optional<nlohmann::json> cancel(const std::string& id);

  /// @brief Cancels every job (running ones end with their best, queued ones at once) and
  /// refuses new ones; returns at once. The destructor waits for the workers.
  void stop();
  /// @brief stop(), then waits until every running job has ended and written its result.
  void drain();

  struct Counts {
    std::size_t queued = 0, running = 0, ended = 0, limit = 0;
  };
  [[nodiscard]] Counts counts() const;

 private:
  struct Job;
  void work();
  void run(Job& job);
  void retire(const std::shared_ptr<Job>& job);  // the mutex held
  [[nodiscard]] std::shared_ptr<Job> findLocked(const std::string& id) const;
  static nlohmann::json describeLocked(const Job& job);

  JobBoardOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::shared_ptr<Job>> queued_;
  std::map<std::string, std::shared_ptr<Job>> running_;
  std::deque<std::shared_ptr<Job>> ended_;
  std::uint64_t next_ = 1;
  std::atomic<bool> stopping_{false};
  Termination::Clock::time_point born_ = Termination::Clock::now();
  std::vector<std::jthread> workers_;
};

}  // namespace sbcorla::server
