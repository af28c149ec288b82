// Solve jobs: started, listed, described, streamed, cancelled, and their solutions.

#include <fmt/format.h>

#include "http_json.hpp"
#include "server_state.hpp"

namespace sbcorla::server {

namespace {

std::string jobId(const httplib::Request& req) { return req.matches[1]; }

HttpError noSuchJob(const std::string& id) { return {404, fmt::format("no job '{}'", id), "id"}; }

JobSpec specFrom(ServerState& s, const std::string& text) {
  JsonBody body(text);
  const auto problem = body.value("problem");
  const auto algorithm = body.string("algorithm");
  const auto parameters = body.object("parameters");
  const auto limit = body.number("time_limit", 0, s.options.maxTimeLimit);
  const auto memory = body.number("memory_limit_mb", 1, 1e9);
  const auto repository = body.string("repository");
  body.finish();
  if (!problem) throw HttpError(400, "problem is required (an id from /api/problems, or {team, task})", "problem");
  JobSpec spec;
  const HeldProblem held = resolveProblem(s.problems, *problem, "problem");
  spec.problemId = held.id;
  spec.problem = held.problem;
  if (algorithm) spec.algorithm = *algorithm;
  if (parameters) spec.parameters = *parameters;
  spec.timeLimitSeconds = limit.value_or(s.options.defaultTimeLimit);
  spec.memoryLimitMb = memory;
  if (repository) {
    spec.repositoryName = *repository;
    spec.repositoryLocation = s.repository(*repository, "repository").location;
  }
  return spec;
}

}  // namespace

void addJobRoutes(ServerState& s) {
  s.add("GET", "/api/jobs", [&s](const httplib::Request&, httplib::Response& res) { replyJson(res, s.jobs.list()); });
  s.add("POST", "/api/jobs", [&s](const httplib::Request& req, httplib::Response& res) {
    if (s.stopping) throw HttpError(503, "the server is stopping");
    replyJson(res, s.jobs.submit(specFrom(s, req.body)), 202);
  });
  s.add("GET", "/api/jobs/{id}", [&s](const httplib::Request& req, httplib::Response& res) {
    const auto job = s.jobs.describe(jobId(req));
    if (!job) throw noSuchJob(jobId(req));
    replyJson(res, *job);
  });
  s.add("GET", "/api/jobs/{id}/solution", [&s](const httplib::Request& req, httplib::Response& res) {
    const JobBoard::SolutionText solution = s.jobs.solution(jobId(req));
    if (!solution.found) throw noSuchJob(jobId(req));
    if (!solution.ready) {
      const auto job = s.jobs.describe(jobId(req));
      throw HttpError(
          409, fmt::format("job {} is {}: it has no solution{}", jobId(req), job->value("state", "?"),
                           job->value("state", "") == "running" || job->value("state", "") == "queued" ? " yet" : ""));
    }
    res.set_content(solution.text, kJsonType);
  });
  s.add("GET", "/api/jobs/{id}/events", [&s](const httplib::Request& req, httplib::Response& res) {
    auto log = s.jobs.events(jobId(req));
    if (!log) throw noSuchJob(jobId(req));
    s.stream(res, log);
  });
  s.add("POST", "/api/jobs/{id}/cancel", [&s](const httplib::Request& req, httplib::Response& res) {
    const auto job = s.jobs.cancel(jobId(req));
    if (!job) throw noSuchJob(jobId(req));
    replyJson(res, *job, 202);
  });
}

}  // namespace sbcorla::server
