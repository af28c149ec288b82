#include "sbcorla/server/planning_server.hpp"

#include <unistd.h>

#include <csignal>
#include <regex>
#include <set>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "http_json.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/service/solve_request.hpp"
#include "server_state.hpp"

namespace sbcorla::server {

bool isLoopback(const std::string& host) { return host == "localhost" || host == "::1" || host.starts_with("127."); }

bool constantTimeEqual(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = static_cast<unsigned char>(i < a.size() ? a[i] : 0);
    const auto y = static_cast<unsigned char>(i < b.size() ? b[i] : 0);
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  return diff == 0;
}

void ServerOptions::validate() const {
  if (!isLoopback(host) && token.empty())
    throw std::invalid_argument(fmt::format(
        "--host {} is not a loopback address: give a bearer token with --token-file (anyone who can reach the "
        "address could otherwise run jobs)",
        host));
  if (port < 0 || port > 65535) throw std::invalid_argument(fmt::format("--port must be in [0, 65535], got {}", port));
  const auto atLeastOne = [](std::size_t v, const char* name) {
    if (v == 0) throw std::invalid_argument(fmt::format("{} must be at least 1, got 0", name));
  };
  atLeastOne(maxJobs, "--jobs");
  atLeastOne(maxSessions, "--max-sessions");
  atLeastOne(maxStreams, "--max-streams");
  atLeastOne(maxBodyBytes, "--max-body");
  atLeastOne(threads, "--threads");
  if (!(maxTimeLimit > 0))
    throw std::invalid_argument(fmt::format("--max-time-limit must be > 0, got {}", maxTimeLimit));
  if (!(defaultTimeLimit > 0 && defaultTimeLimit <= maxTimeLimit))
    throw std::invalid_argument(
        fmt::format("--time-limit must be in (0, {}] (--max-time-limit), got {}", maxTimeLimit, defaultTimeLimit));
  if (!(readTimeoutSeconds > 0))
    throw std::invalid_argument(fmt::format("--read-timeout must be > 0, got {}", readTimeoutSeconds));
  std::set<std::string> names;
  for (const NamedRepository& r : repositories) {
    if (r.name.empty() || r.location.empty())
      throw std::invalid_argument("--repo must be LOCATION or NAME=LOCATION, with neither empty");
    if (!names.insert(r.name).second)
      throw std::invalid_argument(fmt::format("--repo: two repositories are named '{}'", r.name));
  }
  if (!resultsDir.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(resultsDir, ec))
      throw std::invalid_argument(fmt::format("--results {}: no such directory", resultsDir.string()));
    if (::access(resultsDir.c_str(), W_OK | X_OK) != 0)
      throw std::invalid_argument(fmt::format("--results {}: the directory is not writable", resultsDir.string()));
  }
}

ServerState::ServerState(ServerOptions o)
    : options(std::move(o)),
      problems(options.keepProblems),
      jobs(JobBoardOptions{options.maxJobs, options.maxQueued, options.keepJobs, options.resultsDir}),
      sessions(options.maxSessions, 1000) {}

void ServerState::add(const std::string& method, const std::string& path, Handler handler) {
  routes.push_back({method, path});
  const std::string pattern = std::regex_replace(path, std::regex(R"(\{[a-z_]+\})"), "([^/]+)");
  auto wrapped = [handler = std::move(handler)](const httplib::Request& req, httplib::Response& res) {
    try {
      handler(req, res);
    } catch (const HttpError& e) {
      replyJson(res, e.body(), e.status());
    } catch (const InputError& e) {
      replyJson(res, errorBody(e.what(), e.file(), e.line()), 400);
    } catch (const QueueFull& e) {
      replyJson(res, errorBody(e.what()), 503);
    } catch (const TooManySessions& e) {
      replyJson(res, errorBody(e.what()), 503);
    } catch (const std::invalid_argument& e) {  // service::RequestError among them
      replyJson(res, errorBody(e.what()), 400);
    } catch (const nlohmann::json::exception& e) {
      replyJson(res, errorBody(e.what()), 400);
    } catch (const std::exception& e) {
      replyJson(res, errorBody(std::string("internal error: ") + e.what()), 500);
    }
  };
  if (method == "GET")
    http.Get(pattern, wrapped);
  else if (method == "POST")
    http.Post(pattern, wrapped);
  else if (method == "DELETE")
    http.Delete(pattern, wrapped);
  else
    throw std::logic_error("route method " + method);
}

const NamedRepository& ServerState::repository(const std::string& name, const std::string& field) const {
  for (const NamedRepository& r : options.repositories)
    if (r.name == name) return r;
  std::string known;
  for (const NamedRepository& r : options.repositories) known += (known.empty() ? "" : ", ") + r.name;
  throw HttpError(404,
                  fmt::format("{}: no repository '{}' (the server has {})", field, name,
                              known.empty() ? "none: start it with --repo" : known),
                  field);
}

void ServerState::stream(httplib::Response& res, const std::shared_ptr<const EventLog>& log) {
  if (streams.fetch_add(1) >= options.maxStreams) {
    --streams;
    throw HttpError(503, fmt::format("{} event streams are open, the most the server holds", options.maxStreams));
  }
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, log, next = std::size_t{0}](std::size_t, httplib::DataSink& sink) mutable {
        const EventLog::Slice slice =
            log->readFrom(next, std::chrono::milliseconds(1000), [this] { return stopping.load(); });
        std::string out;
        for (const LoggedEvent& e : slice.events) out += fmt::format("event: {}\ndata: {}\n\n", e.name, e.data);
        next = slice.next;
        if (out.empty() && !slice.ended) out = ": waiting\n\n";  // finds a client that has gone
        if (!sink.write(out.data(), out.size())) return false;
        if (slice.ended || stopping) sink.done();
        return true;
      },
      [this](bool) { --streams; });
}

PlanningServer::PlanningServer(ServerOptions options) {
  options.validate();
  state_ = std::make_unique<ServerState>(std::move(options));
  ServerState& s = *state_;
  const std::size_t threads = s.options.threads;
  s.http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  s.http.set_payload_max_length(s.options.maxBodyBytes);
  const auto seconds = static_cast<time_t>(s.options.readTimeoutSeconds);
  const auto micros = static_cast<time_t>((s.options.readTimeoutSeconds - static_cast<double>(seconds)) * 1e6);
  s.http.set_read_timeout(seconds, micros);
  s.http.set_write_timeout(seconds, micros);
  s.http.set_keep_alive_timeout(5);
  s.http.set_pre_routing_handler([&s](const httplib::Request& req, httplib::Response& res) {
    if (s.options.token.empty() || !req.path.starts_with("/api/")) return httplib::Server::HandlerResponse::Unhandled;
    const std::string given = req.get_header_value("Authorization");
    if (constantTimeEqual(given, "Bearer " + s.options.token)) return httplib::Server::HandlerResponse::Unhandled;
    res.set_header("WWW-Authenticate", "Bearer");
    replyJson(
        res,
        errorBody(given.empty() ? "this server needs Authorization: Bearer TOKEN" : "wrong token", "Authorization"),
        401);
    return httplib::Server::HandlerResponse::Handled;
  });
  s.http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    std::string message = fmt::format("{} {}: refused with status {}", req.method, req.path, res.status);
    if (res.status == 404) message = fmt::format("no such endpoint: {} {} (docs/openapi.yaml)", req.method, req.path);
    if (res.status == 413) message = "the body is larger than the server takes (--max-body)";
    replyJson(res, errorBody(message), res.status);
  });
  s.http.set_exception_handler([](const httplib::Request&, httplib::Response& res, const std::exception_ptr& ep) {
    std::string what = "unknown";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    replyJson(res, errorBody("internal error: " + what), 500);
  });
  addPageRoutes(s);
  addProblemRoutes(s);
  addJobRoutes(s);
  addSessionRoutes(s);
  addRepositoryRoutes(s);
}

PlanningServer::~PlanningServer() { stop(); }

int PlanningServer::bind() {
  // A client that goes away mid-reply must not end the process: writes then fail instead.
  std::signal(SIGPIPE, SIG_IGN);
  ServerState& s = *state_;
  if (s.options.port == 0) {
    s.port = s.http.bind_to_any_port(s.options.host);
  } else if (s.http.bind_to_port(s.options.host, s.options.port)) {
    s.port = s.options.port;
  }
  if (s.port <= 0)
    throw std::runtime_error(fmt::format("cannot listen on {}:{} (in use, or not an address of this machine)",
                                         s.options.host, s.options.port));
  return s.port;
}

void PlanningServer::serve() { state_->http.listen_after_bind(); }

void PlanningServer::stop() {
  ServerState& s = *state_;
  if (s.stopping.exchange(true)) return;
  s.jobs.drain();  // running jobs stop, end with their best and write it
  s.sessions.closeAll();
  s.http.stop();
}

int PlanningServer::port() const { return state_->port; }
const std::vector<Route>& PlanningServer::routes() const { return state_->routes; }
const ServerOptions& PlanningServer::options() const { return state_->options; }

}  // namespace sbcorla::server
