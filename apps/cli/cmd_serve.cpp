// sbcorla serve: the planning server (docs/server.md) until SIGINT or SIGTERM.

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "file_plan.hpp"
#include "interrupt.hpp"
#include "open_repository.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/server/planning_server.hpp"
#include "sbcorla/util/memory.hpp"
#include "validators.hpp"

namespace sbcorla::cli {

namespace {

struct ServeOptions {
  server::ServerOptions server;
  std::string tokenFile;
  std::vector<std::string> repos;
  double maxBodyMb = 16;
  std::string webRoot;
  std::string results;
};

/// The token in `path`: its first line, without surrounding blanks; it must not be empty.
std::string readToken(const std::string& path) {
  std::string text = readInputText(path);
  const std::size_t end = text.find_first_of("\r\n");
  if (end != std::string::npos) text.resize(end);
  const auto first = text.find_first_not_of(" \t");
  const auto last = text.find_last_not_of(" \t");
  if (first == std::string::npos) throw InputError(path, 1, 0, "--token-file: the file holds no token");
  text = text.substr(first, last - first + 1);
  if (text.size() < 16) throw InputError(path, 1, 0, "--token-file: the token must be at least 16 characters");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && (st.st_mode & (S_IRGRP | S_IROTH)))
    fmt::print(stderr, "warning: {}: the token file is readable by other users (chmod 600 it)\n", path);
  return text;
}

/// `[NAME=]LOCATION`; a location without a name is called "default" (one only).
std::vector<server::NamedRepository> namedRepositories(const std::vector<std::string>& given) {
  std::vector<server::NamedRepository> out;
  for (const std::string& g : given) {
    const auto eq = g.find('=');
    // A location of its own may hold '=' (a PostgreSQL connection string) only after "://".
    const auto scheme = g.find("://");
    if (eq != std::string::npos && (scheme == std::string::npos || eq < scheme))
      out.push_back({g.substr(0, eq), g.substr(eq + 1)});
    else
      out.push_back({"default", g});
  }
  return out;
}

/// Writes a line on stderr, which may be a pipe already closed (`| head`): a message that
/// cannot be written must not stop the shutdown.
void say(const std::string& line) noexcept {
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
}

/// Stops the server on every way out of runServe, before the thread serving it is joined.
struct StopOnExit {
  server::PlanningServer& planner;
  explicit StopOnExit(server::PlanningServer& p) : planner(p) {}
  StopOnExit(const StopOnExit&) = delete;
  StopOnExit& operator=(const StopOnExit&) = delete;
  ~StopOnExit() { planner.stop(); }
};

int runServe(ServeOptions& o) {
  server::ServerOptions& s = o.server;
  FilePlan files;
  files.input("--token-file", o.tokenFile);
  if (!o.tokenFile.empty()) s.token = readToken(o.tokenFile);
  s.repositories = namedRepositories(o.repos);
  for (const server::NamedRepository& r : s.repositories) {  // a bad one is told now, not at its first request
    const bool exists = repositoryExists(r.location);
    planRepository(files, "--repo", r.location, !exists);
    if (exists) static_cast<void>(openRepository(r.location, false));
  }
  s.maxBodyBytes = static_cast<std::size_t>(o.maxBodyMb * 1024 * 1024);
  s.webRoot = o.webRoot.empty() ? std::filesystem::path(SBCORLA_WEB_ROOT) : std::filesystem::path(o.webRoot);
  s.resultsDir = o.results;
  // Jobs come and go on many threads; arenas per thread would keep what each freed.
  limitAllocatorArenas(static_cast<int>(std::max(2u, std::thread::hardware_concurrency())));
  std::unique_ptr<server::PlanningServer> planner;
  try {
    planner = std::make_unique<server::PlanningServer>(s);
    planner->bind();
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kFailure;
  }
  const StopOnSignal signals;
  std::jthread serving([&] { planner->serve(); });
  {
    const StopOnExit stopping{*planner};
    const std::string listening =
        fmt::format("sbcorla serve: listening on http://{}:{}\n",
                    s.host.find(':') == std::string::npos ? s.host : "[" + s.host + "]", planner->port());
    std::fputs(listening.c_str(), stdout);
    std::fflush(stdout);
    if (!std::filesystem::exists(s.webRoot / "index.html"))
      say(fmt::format("note: no web page in {} (run scripts/setup.sh to build it); the API is served\n",
                      s.webRoot.string()));
    while (!signals.flag()->load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    say("sbcorla serve: stopping: the running jobs end with their best solutions\n");
  }
  serving.join();
  say("sbcorla serve: stopped\n");
  return kOk;
}

}  // namespace

Command addServeCommand(CLI::App& root) {
  auto o = std::make_shared<ServeOptions>();
  CLI::App* app = root.add_subcommand(
      "serve",
      "The planning server: problems, solve jobs with live progress (Server-Sent Events), online sessions, "
      "repositories and the validator over HTTP/JSON (docs/server.md, docs/openapi.yaml), and a web page at /. "
      "SIGINT or SIGTERM cancels the running jobs, lets each keep (and with --results write) its best solution, "
      "and exits 0.");
  server::ServerOptions& s = o->server;
  app->add_option("--host", s.host, "Address to listen on; any other than loopback needs --token-file")
      ->capture_default_str();
  app->add_option("--port", s.port, "Port (0: any free one; the line 'listening on' tells which)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app->add_option("--token-file", o->tokenFile,
                  "File whose first line is the bearer token every /api/ request must send "
                  "(Authorization: Bearer TOKEN); at least 16 characters");
  app->add_option("--jobs", s.maxJobs, "Solve jobs that run at once (the rest wait in the queue)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app->add_option("--queue", s.maxQueued, "Jobs that may wait; beyond, a new job gets 503")->capture_default_str();
  app->add_option("--keep-jobs", s.keepJobs, "Ended jobs kept with their solutions (the oldest are forgotten)")
      ->capture_default_str();
  app->add_option("--max-sessions", s.maxSessions, "Online sessions open at once")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app->add_option("--max-streams", s.maxStreams, "Event streams open at once; beyond, 503")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app->add_option("--max-body-mb", o->maxBodyMb, "Largest request body in MB; larger ones get 413")
      ->check(positiveFinite())
      ->capture_default_str();
  app->add_option("--time-limit", s.defaultTimeLimit, "A job's time limit in seconds when its request gives none")
      ->check(positiveFinite())
      ->capture_default_str();
  app->add_option("--max-time-limit", s.maxTimeLimit, "The largest time limit a request may ask for")
      ->check(positiveFinite())
      ->capture_default_str();
  app->add_option("--read-timeout", s.readTimeoutSeconds,
                  "Seconds a client may take to send its request before it is dropped")
      ->check(positiveFinite())
      ->capture_default_str();
  app->add_option("--threads", s.threads, "Connections served at once (event streams hold one each)")
      ->check(CLI::Range(4, 4096))
      ->capture_default_str();
  app->add_option("--repo", o->repos,
                  "[NAME=]LOCATION: a repository the API offers under NAME (default: 'default'); repeatable. Jobs and "
                  "sessions name it; they reach no other");
  app->add_option("--results", o->results, "Directory where each ended job's solution is written as ID.json")
      ->check(CLI::ExistingDirectory);
  app->add_option("--web-root", o->webRoot, "Directory of the web page (index.html, assets/); default: the build's");
  return {app, [o] { return runServe(*o); }};
}

}  // namespace sbcorla::cli
