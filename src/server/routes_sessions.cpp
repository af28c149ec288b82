// Online sessions: opened on a problem, fed events, streamed, closed.

#include <fmt/format.h>

#include "http_json.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "server_state.hpp"

namespace sbcorla::server {

namespace {

std::string sessionId(const httplib::Request& req) { return req.matches[1]; }

HttpError noSuchSession(const std::string& id) { return {404, fmt::format("no session '{}'", id), "id"}; }

}  // namespace

void addSessionRoutes(ServerState& s) {
  s.add("GET", "/api/sessions",
        [&s](const httplib::Request&, httplib::Response& res) { replyJson(res, s.sessions.list()); });
  s.add("POST", "/api/sessions", [&s](const httplib::Request& req, httplib::Response& res) {
    if (s.stopping) throw HttpError(503, "the server is stopping");
    JsonBody body(req.body);
    const auto problem = body.value("problem");
    const auto improve = body.number("improve_seconds", 0, s.options.maxTimeLimit);
    const auto repository = body.string("repository");
    const auto parameters = body.object("parameters");
    body.finish();
    if (!problem) throw HttpError(400, "problem is required (an id from /api/problems, or {team, task})", "problem");
    const HeldProblem held = resolveProblem(s.problems, *problem, "problem");
    SessionSpec spec;
    spec.problemId = held.id;
    spec.problem = held.problem;
    spec.improveSeconds = improve.value_or(1.0);
    if (parameters) spec.parameters = *parameters;
    if (repository) {
      spec.repositoryName = *repository;
      const NamedRepository& r = s.repository(*repository, "repository");
      try {
        spec.store = openStore(r.location, StoreAccess::ReadWrite);  // accommodation's evidence is saved to it
      } catch (const std::exception& e) {
        throw HttpError(400, fmt::format("repository {}: {}", r.name, e.what()), "repository");
      }
    }
    try {
      replyJson(res, s.sessions.open(std::move(spec)), 201);
    } catch (const std::invalid_argument& e) {
      throw HttpError(400, e.what(), "parameters");
    }
  });
  s.add("GET", "/api/sessions/{id}", [&s](const httplib::Request& req, httplib::Response& res) {
    const auto session = s.sessions.describe(sessionId(req));
    if (!session) throw noSuchSession(sessionId(req));
    replyJson(res, *session);
  });
  s.add("DELETE", "/api/sessions/{id}", [&s](const httplib::Request& req, httplib::Response& res) {
    const auto session = s.sessions.close(sessionId(req));
    if (!session) throw noSuchSession(sessionId(req));
    replyJson(res, *session);
  });
  s.add("POST", "/api/sessions/{id}/events", [&s](const httplib::Request& req, httplib::Response& res) {
    if (const std::size_t bad = invalidUtf8At(req.body); bad != std::string_view::npos)
      throw HttpError(400, fmt::format("the events are not UTF-8 (byte {})", bad + 1), {}, lineOfOffset(req.body, bad));
    std::optional<nlohmann::json> answer;
    try {
      answer = s.sessions.post(sessionId(req), req.body);
    } catch (const SessionClosed& e) {
      throw HttpError(409, e.what());
    }
    if (!answer) throw noSuchSession(sessionId(req));
    replyJson(res, *answer);
  });
  s.add("GET", "/api/sessions/{id}/stream", [&s](const httplib::Request& req, httplib::Response& res) {
    auto log = s.sessions.outputs(sessionId(req));
    if (!log) throw noSuchSession(sessionId(req));
    s.stream(res, log);
  });
}

}  // namespace sbcorla::server
