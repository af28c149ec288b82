// sbcorla online: a planning session driven through a pipe. Events come in as JSON lines on
// standard input; every plan goes out as a JSON line on standard output (docs/online.md).

#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "file_plan.hpp"
#include "interrupt.hpp"
#include "open_repository.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/online/evidence_store.hpp"
#include "sbcorla/online/online_session.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "solver_options.hpp"
#include "validators.hpp"

namespace sbcorla::cli {
namespace {

struct OnlineOptions {
  std::string team, task, algo = "hybrid";
  std::optional<std::string> repo;
  std::optional<double> minSuccess;
  double improveSeconds = 2, repairSeconds = 1, priorStrength = 10, forgetting = 1, optimism = 1, changeWeight = 0;
  bool noAccommodation = false, anyChanges = false, brief = false;
  std::vector<std::string> settings;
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

/// Standard output, one JSON object per line, from the reading thread and the improver.
class Output {
 public:
  void line(const nlohmann::ordered_json& j) {
    const std::lock_guard lock(mutex_);
    std::fputs((j.dump() + "\n").c_str(), stdout);
    std::fflush(stdout);
  }

 private:
  std::mutex mutex_;
};

nlohmann::ordered_json planLine(const OnlineSession& s, const PlanVersion& v, bool brief) {
  const Problem& p = s.problem();
  nlohmann::ordered_json j;
  j["type"] = "plan";
  j["version"] = v.version;
  j["cause"] = v.cause;
  j["source"] = v.source;
  j["robots"] = p.team.robotCount();
  j["served"] = v.figures.assigned.size();
  auto assigned = nlohmann::ordered_json::array();
  for (RobotId r : v.figures.assigned) assigned.push_back(p.team.robot(r).id);
  j["assigned"] = std::move(assigned);
  j["cost"] = v.figures.cost;
  j["success_probability"] = v.figures.successProbability;
  j["latency_ms"] = v.latencySeconds * 1000.0;
  j["robots_kept"] = v.robotsKept;
  const auto links = [](const std::vector<PlanLink>& list) {
    auto a = nlohmann::ordered_json::array();
    for (const auto& l : list) a.push_back({{"from", l.from}, {"to", l.to}, {"info", l.info}});
    return a;
  };
  j["change"] = {{"robots", v.change.robotsChanged},
                 {"links_added", links(v.change.linksAdded)},
                 {"links_removed", links(v.change.linksRemoved)}};
  if (!brief) j["solution"] = solutionToJson(p, v.solution, v.source);
  return j;
}

int runOnline(const OnlineOptions& o) {
  FilePlan files;
  files.input("--team", o.team).input("--task", o.task);
  Problem problem = readProblem(o.team, o.task.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.task));
  if (o.minSuccess) problem.task.minSuccess = *o.minSuccess;
  OnlineParams params;
  params.improveAlgo = o.algo;
  params.repairSeconds = o.repairSeconds;
  params.changeWeight = o.changeWeight;
  params.fewestChanges = !o.anyChanges;
  params.accommodation.enabled = !o.noAccommodation;
  params.accommodation.priorStrength = o.priorStrength;
  params.accommodation.forgetting = o.forgetting;
  params.accommodation.optimism = o.optimism;
  const SolverEntry* entry = findSolver(o.algo);
  if (!entry) {
    fmt::print(stderr, "error: --algo must be one of {}, got '{}'\n", solverNames(), o.algo);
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
  std::unique_ptr<OnlineSession> session;
  try {
    session = std::make_unique<OnlineSession>(problem, params);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  }
  Output out;
  out.line(planLine(*session, session->plan(), o.brief));
  if (o.repo) {
    loadEvidence(*store, session->accommodation());
    const std::uint64_t before = session->plan().version;
    if (!session->accommodation().evidence().empty()) session->refreshEstimates("evidence from " + *o.repo);
    if (session->plan().version != before) out.line(planLine(*session, session->plan(), o.brief));
  }

  const StopOnSignal signals;
  std::atomic<bool> stopImproving{false};
  std::jthread improver;
  const auto stopImprover = [&] {
    if (!improver.joinable()) return;
    stopImproving.store(true);
    improver.join();
  };
  const auto startImprover = [&] {
    if (o.improveSeconds <= 0) return;
    stopImproving.store(false);
    improver = std::jthread([&] {
      Termination t;
      t.timeLimit(o.improveSeconds).cancelOn(&stopImproving).cancelOn(signals.flag());
      try {
        session->improve(t, [&](const PlanVersion& v) { out.line(planLine(*session, v, o.brief)); });
      } catch (const std::exception& e) {
        out.line({{"type", "error"}, {"message", std::string("improvement failed: ") + e.what()}});
      }
    });
  };
  startImprover();

  LineReader reader;
  std::size_t lineNo = 0, refused = 0;
  while (const auto text = reader.next(*signals.flag())) {
    ++lineNo;
    if (text->find_first_not_of(" \t\r") == std::string::npos) continue;
    stopImprover();
    try {
      const OnlineEvent event = eventFromJson(nlohmann::json::parse(*text));
      const std::uint64_t before = session->plan().version;
      const PlanVersion& v = session->apply(event);
      // Saved before the improvement starts, so that its chunk searches rank by it.
      if (o.repo && event.kind == OnlineEvent::Kind::Outcomes) saveLearned(*store, session->accommodation());
      if (v.version != before) {
        out.line(planLine(*session, v, o.brief));
        startImprover();
      } else {
        out.line({{"type", "unchanged"}, {"version", v.version}, {"cause", describe(event)}});
      }
    } catch (const nlohmann::json::parse_error& e) {
      ++refused;
      const std::string why = fmt::format("<stdin>:{}: not JSON: {}", lineNo, e.what());
      fmt::print(stderr, "error: {}\n", why);
      out.line({{"type", "error"}, {"line", lineNo}, {"message", why}});
    } catch (const std::invalid_argument& e) {
      ++refused;
      const std::string why = fmt::format("<stdin>:{}: {}", lineNo, e.what());
      fmt::print(stderr, "error: {}\n", why);
      out.line({{"type", "error"}, {"line", lineNo}, {"message", why}});
    }
  }
  // At the end of the input the last improvement runs out its time; a signal cuts it short.
  if (improver.joinable()) improver.join();
  if (store) saveLearned(*store, session->accommodation());
  if (signals.flag()->load()) fmt::print(stderr, "note: stopped by a signal after {} events\n", lineNo);
  return refused == 0 ? kOk : kBadInput;
}

}  // namespace

Command addOnlineCommand(CLI::App& root) {
  auto o = std::make_shared<OnlineOptions>();
  CLI::App* app = root.add_subcommand(
      "online", "Plan for a team that changes: events in as JSON lines on stdin, plans out as JSON lines on stdout.");
  app->add_option("--team", o->team, "Team YAML file (or team + task)")->required()->check(CLI::ExistingFile);
  app->add_option("--task", o->task, "Task YAML file")->check(CLI::ExistingFile);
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
  app->add_option("--repair-seconds", o->repairSeconds, "Time limit of one repair")
      ->check(positiveFinite())
      ->capture_default_str();
  app->add_option("--min-success", o->minSuccess,
                  "A robot counts as served only if its flows succeed with at least this probability (overrides "
                  "the task's min_success)")
      ->check(CLI::Range(0.0, 1.0));
  app->add_option("--prior-strength", o->priorStrength,
                  "Accommodation: pseudo-observations of each schema's declared success")
      ->check(positiveFinite())
      ->capture_default_str();
  app->add_option("--forgetting", o->forgetting,
                  "Accommodation: weight old evidence keeps at each outcomes event, in (0,1] (1: none), so that a "
                  "distrusted robot is tried again")
      ->capture_default_str();
  app->add_option("--optimism", o->optimism,
                  "Accommodation: benefit of the doubt in standard deviations; an estimate under the declared "
                  "success is planned as min(declared, mean + optimism * sd), so that a robot distrusted on few "
                  "outcomes is tried again (0: the posterior mean)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app->add_flag("--no-accommodation", o->noAccommodation, "Count outcomes but plan with the declared success");
  app->add_option("--change-weight", o->changeWeight, "Cost units one changed robot weighs against cost")
      ->check(nonNegativeFinite())
      ->capture_default_str();
  app->add_flag("--any-changes", o->anyChanges,
                "Do not prefer, among plans of the same rank, the one that changes fewer robots");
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
