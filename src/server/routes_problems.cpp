// Problems (posted or generated) and the validator.

#include <fmt/format.h>

#include "http_json.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "server_state.hpp"

namespace sbcorla::server {

namespace {

/// The largest team the server generates.
constexpr long long kMaxGeneratedRobots = 10000;

}  // namespace

void addProblemRoutes(ServerState& s) {
  s.add("GET", "/api/problems", [&s](const httplib::Request&, httplib::Response& res) {
    nlohmann::json all = nlohmann::json::array();
    for (const HeldProblem& h : s.problems.list()) all.push_back(problemSummary(h, false));
    replyJson(res, all);
  });
  s.add("POST", "/api/problems", [&s](const httplib::Request& req, httplib::Response& res) {
    replyJson(res, problemSummary(problemFromBody(s.problems, req.body), false), 201);
  });
  s.add("POST", "/api/problems/generate", [&s](const httplib::Request& req, httplib::Response& res) {
    JsonBody body(req.body);
    const auto app = body.string("application");
    const auto robots = body.integer("robots", 1, kMaxGeneratedRobots);
    const auto seed = body.integer("seed", 0, std::numeric_limits<long long>::max());
    body.finish();
    if (!app) throw HttpError(400, "application is required (A, B, C or D)", "application");
    if (!robots) throw HttpError(400, "robots is required (the team's size)", "robots");
    try {
      const HeldProblem h =
          s.problems.generate(*app, static_cast<int>(*robots), static_cast<std::uint64_t>(seed.value_or(1)));
      replyJson(res, problemSummary(h, false), 201);
    } catch (const std::invalid_argument& e) {
      throw HttpError(400, e.what(),
                      std::string(e.what()).starts_with("application must be") ? "application" : "robots");
    }
  });
  s.add("GET", "/api/problems/{id}", [&s](const httplib::Request& req, httplib::Response& res) {
    const auto held = s.problems.find(req.matches[1]);
    if (!held) throw HttpError(404, fmt::format("no problem '{}'", req.matches[1].str()), "id");
    replyJson(res, problemSummary(*held, true));
  });
  s.add("POST", "/api/check", [&s](const httplib::Request& req, httplib::Response& res) {
    const CheckedSolution checked = checkedSolutionFrom(s.problems, req.body);
    const HeldProblem& held = checked.problem;
    const ValidationReport& report = checked.report;
    nlohmann::json violations = nlohmann::json::array();
    for (const Violation& v : report.violations)
      violations.push_back({{"rule", std::string(ruleName(v.rule))}, {"message", v.message}});
    nlohmann::json assigned = nlohmann::json::array();
    const auto robots = held.problem->team.robots();
    for (const RobotId r : report.figures.assigned)
      if (r < robots.size()) assigned.push_back(robots[r].id);
    replyJson(res, {{"problem", held.id},
                    {"valid", report.valid()},
                    {"violations", std::move(violations)},
                    {"assigned", std::move(assigned)},
                    {"complete", report.figures.complete},
                    {"cost", report.figures.cost},
                    {"success_probability", report.figures.successProbability}});
  });
}

}  // namespace sbcorla::server
