// sbcorla online: a planning session driven through a pipe. Events come in as JSON lines on
// standard input; every plan goes out as a JSON line on standard output (docs/online.md).

#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "file_plan.hpp"
#include "interrupt.hpp"
#include "open_repository.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/online/online_session.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/service/online_driver.hpp"
#include "solver_flags.hpp"
#include "solver_options.hpp"
#include "validators.hpp"

namespace sbcorla::cli {
namespace {

struct OnlineOptions {
  std::string team, task, algo = "hybrid";
  std::optional<std::string> repo;
  std::optional<double> minSuccess;
  double improveSeconds = 2;
  bool brief = false;
  std::vector<std::string> settings;
  ParamFlags session;  // the session's and accommodation's parameters (onlineParamTable)
};

/// Reads standard input line by line, waking every `pollMs` so that a signal is seen even
/// while no line arrives.
class LineReader {
 public:
  /// The next line, or nullopt at the end of the input or once `stop` is set.
  std::optional<std::string> next(const std::atomic<bool>& stop) {
    while (true) {
      if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      if (eof_) {
        if (buffer_.empty()) return std::nullopt;
        return std::exchange(buffer_, {});
      }
      if (stop.load()) return std::nullopt;
      pollfd fd{STDIN_FILENO, POLLIN, 0};
      constexpr int kPollMs = 100;
      const int ready = ::poll(&fd, 1, kPollMs);
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) continue;
      char chunk[1 << 14];
      const ssize_t n = ::read(STDIN_FILENO, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        eof_ = true;
        continue;
      }
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

 private:
  std::string buffer_;
  bool eof_ = false;
};

int runOnline(const OnlineOptions& o) {
  FilePlan files;
  files.input("--team", o.team).input("--task", o.task);
  Problem problem = readProblem(o.team, o.task.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.task));
  if (o.minSuccess) problem.task.minSuccess = *o.minSuccess;
  const SolverEntry* entry = findSolver(o.algo);
  if (!entry) {
    fmt::print(stderr, "error: --algo must be one of {}, got '{}'\n", solverNames(), o.algo);
    return kBadInput;
  }
  OnlineParams params;
  try {
    nlohmann::json given = {{"improve_algo", o.algo}};
    for (const auto& flag : o.session)
      if (flag->option->count() > 0)
        given[flag->key] = flagValue(*flag, [](const std::string& key, std::string_view text) {
          return onlineParamTable().valueFromText(key, text);
        });
    params = onlineParamTable().fromJson(given);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  }
  if (const auto error = applySettings(*entry, o.settings, params.improveParams)) {
    fmt::print(stderr, "error: {}\n", *error);
    return kBadInput;
  }
  std::shared_ptr<LearnedStore> store;
  if (o.repo) {
    planRepository(files, "--repo", *o.repo, true);
    store = openRepository(*o.repo, true);  // a chunk repository, created if missing
    params.store = store;
  }
  const StopOnSignal signals;
  service::OnlineDriverOptions options;
  options.improveSeconds = o.improveSeconds;
  options.brief = o.brief;
  options.cancel = signals.flag();
  std::unique_ptr<service::OnlineDriver> driver;
  try {
    driver = std::make_unique<service::OnlineDriver>(problem, params, options, [](const nlohmann::ordered_json& j) {
      std::fputs((j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n").c_str(), stdout);
      std::fflush(stdout);
    });
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  }
  LineReader reader;
  std::size_t lineNo = 0;
  while (const auto text = reader.next(*signals.flag())) {
    ++lineNo;
    if (text->find_first_not_of(" \t\r") == std::string::npos) continue;
    if (const auto refused = driver->submit(*text, lineNo)) fmt::print(stderr, "error: {}\n", *refused);
  }
  // At the end of the input the last improvement runs out its time; a signal cuts it short.
  driver->finish();
  if (signals.flag()->load()) fmt::print(stderr, "note: stopped by a signal after {} events\n", lineNo);
  return driver->refused() == 0 ? kOk : kBadInput;
}

}  // namespace

Command addOnlineCommand(CLI::App& root) {
  auto o = std::make_shared<OnlineOptions>();
  CLI::App* app = root.add_subcommand(
      "online", "Plan for a team that changes: events in as JSON lines on stdin, plans out as JSON lines on stdout.");
  app->add_option("--team", o->team, "Team YAML file (or team + task)")->required()->check(CLI::ExistingFile);
  app->add_option("--task", o->task, "Task YAML file")->check(CLI::ExistingFile);
  addLockTimeoutOption(app);
  app->add_option("--repo", o->repo,
                  "Repository: its chunks serve the improvement's chunk searches, and what accommodation learns "
                  "is loaded from and added to it (table online_evidence); created when missing");
  app->add_option("--algo", o->algo, "What improves each repaired plan (default: hybrid, the portfolio)")
      ->capture_default_str();
  app->add_option("--set", o->settings, "KEY=VALUE: a parameter of --algo (repeatable), as for solve");
  app->add_option("--improve-seconds", o->improveSeconds,
                  "Seconds of improvement after each event that changes the plan (0: repair only)")
      ->check(nonNegativeFinite())
      ->capture_default_str();
  app->add_option("--min-success", o->minSuccess,
                  "A robot counts as served only if its flows succeed with at least this probability (overrides "
                  "the task's min_success)")
      ->check(CLI::Range(0.0, 1.0));
  addParamFlags(app, onlineParamTable().info(), "Session (sbcorla params: online)", o->session);
  app->add_flag("--brief", o->brief, "Plans without their solution graph");
  app->footer(
      "Events (one JSON object per line):\n"
      "  {\"event\":\"join\",\"robot\":{\"id\":\"r9\",\"sensors\":[\"gps\",\"comm\"],\"type\":\"5\"}}\n"
      "  {\"event\":\"leave\",\"robot\":\"r3\"}\n"
      "  {\"event\":\"sensor_failed\",\"robot\":\"r2\",\"sensor\":\"camera\"}   (and sensor_repaired)\n"
      "  {\"event\":\"task\",\"requires\":[\"f1\"],\"min_success\":0.9}\n"
      "  {\"event\":\"outcomes\",\"plan\":3,\"outcomes\":[{\"node\":\"n4\",\"ok\":false},"
      "{\"robot\":\"r1\",\"schema\":\"ps5\",\"ok\":true}]}\n"
      "Output lines: {\"type\":\"plan\",...} for every new plan (version, cause, source, served, cost, "
      "latency_ms, change, solution), {\"type\":\"unchanged\"} when an event changes no plan, "
      "{\"type\":\"error\",\"line\":N} for an event refused (the session goes on; exit 2 at the end).\n"
      "Ctrl-C stops; a second one exits at once.");
  return {app, [o] { return runOnline(*o); }};
}

}  // namespace sbcorla::cli
