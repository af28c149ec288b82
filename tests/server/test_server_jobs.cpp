// Solve jobs through the server: the dissertation's optimum, progress streamed in order,
// cancellation ending with the best valid plan, the queue and its limit, and stop().

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "server/server_fixture.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"

namespace sbcorla::test {
namespace {

/// The job's solution, checked against `problem` by the validator (independently of the server).
ValidationReport checkedSolution(httplib::Client& c, const std::string& job, const Problem& problem) {
  const auto res = c.Get(("/api/jobs/" + job + "/solution").c_str());
  EXPECT_EQ(res->status, 200) << res->body;
  return checkSolution(problem, parseSolutionText(res->body, job));
}

std::string startJob(httplib::Client& c, const nlohmann::json& request) {
  const auto res = postJson(c, "/api/jobs", request);
  EXPECT_EQ(res->status, 202) << res->body;
  return bodyOf(res).value("id", "");
}

std::string generated(httplib::Client& c, const std::string& app, int robots) {
  const auto res = postJson(c, "/api/problems/generate", {{"application", app}, {"robots", robots}, {"seed", 1}});
  EXPECT_EQ(res->status, 201) << res->body;
  return bodyOf(res).value("id", "");
}

TEST(ServerJobs, TheDissertationExampleEndsAtItsProvenOptimum) {
  RunningServer s;
  auto c = s.client();
  const std::string problem = bodyOf(postJson(*c, "/api/problems", dissertationTexts()))["id"];
  const std::string id = startJob(*c, {{"problem", problem}, {"algorithm", "exact"}, {"time_limit", 30}});
  const nlohmann::json job = waitForJob(*c, id);
  EXPECT_EQ(job["state"], "done");
  EXPECT_EQ(job["status"], "optimal");
  EXPECT_DOUBLE_EQ(job["cost"].get<double>(), 17.0);
  EXPECT_EQ(job["assigned"], 5);
  const ValidationReport report = checkedSolution(*c, id, dissertation());
  EXPECT_TRUE(report.valid()) << dump(report);
  EXPECT_DOUBLE_EQ(report.figures.cost, 17.0);
}

TEST(ServerJobs, ProgressIsStreamedInOrderAndEndsWithTheJob) {
  RunningServer s;
  auto c = s.client();
  const std::string problem = generated(*c, "A", 10);
  const std::string id = startJob(*c, {{"problem", problem}, {"algorithm", "hybrid"}, {"time_limit", 1}});
  const auto events = readStream(*c, "/api/jobs/" + id + "/events");
  ASSERT_GE(events.size(), 3u);
  EXPECT_EQ(events.front().name, "state");
  EXPECT_EQ(events.back().name, "end");
  EXPECT_EQ(events.back().data["state"], "done");
  std::size_t improvements = 0;
  double lastCost = 1e300;
  std::size_t lastAssigned = 0;
  for (const StreamedEvent& e : events) {
    if (e.name != "progress" || !e.data["improved"].get<bool>()) continue;
    ++improvements;
    const std::size_t assigned = e.data["assigned"];
    const double cost = e.data["cost"];
    // Each improvement comes first in the order of solutions: more robots, or as many for less.
    EXPECT_TRUE(assigned > lastAssigned || (assigned == lastAssigned && cost < lastCost + 1e-9))
        << assigned << " robots at " << cost << " after " << lastAssigned << " at " << lastCost;
    lastAssigned = assigned;
    lastCost = cost;
    EXPECT_EQ(e.data["robots"], 10);
    EXPECT_FALSE(e.data["source"].get<std::string>().empty());  // the portfolio names its member
  }
  EXPECT_GE(improvements, 1u);
  EXPECT_EQ(events.back().data["assigned"], lastAssigned);
  // A stream opened after the end replays it whole.
  const auto replay = readStream(*c, "/api/jobs/" + id + "/events");
  ASSERT_EQ(replay.size(), events.size());
  EXPECT_EQ(replay.back().data, events.back().data);
}

TEST(ServerJobs, ACancelledJobEndsWithItsBestValidPlan) {
  RunningServer s;
  auto c = s.client();
  const std::string problem = generated(*c, "A", 25);
  const std::string id = startJob(*c, {{"problem", problem}, {"algorithm", "hybrid"}, {"time_limit", 120}});
  // Cancelled once a first plan is reported.
  readStream(*c, "/api/jobs/" + id + "/events", [](const std::vector<StreamedEvent>& events) {
    return !events.empty() && events.back().name == "progress" && events.back().data["assigned"].get<int>() > 0;
  });
  const auto cancelled = c->Post(("/api/jobs/" + id + "/cancel").c_str());
  EXPECT_EQ(cancelled->status, 202);
  const nlohmann::json job = waitForJob(*c, id);
  EXPECT_EQ(job["state"], "cancelled");
  EXPECT_EQ(job["stats"]["stopped_by"], "cancelled");
  EXPECT_GT(job["assigned"].get<int>(), 0);
  const ValidationReport report = checkedSolution(*c, id, generateApplication(Application::A, 25, 1));
  EXPECT_TRUE(report.valid()) << dump(report);
  EXPECT_EQ(report.figures.assigned.size(), job["assigned"].get<std::size_t>());
}

TEST(ServerJobs, JobsBeyondTheLimitWaitAndAFullQueueRefuses) {
  server::ServerOptions o;
  o.maxJobs = 1;
  o.maxQueued = 1;
  RunningServer s(o);
  auto c = s.client();
  const std::string problem = generated(*c, "A", 25);
  const nlohmann::json request = {{"problem", problem}, {"algorithm", "ca"}, {"time_limit", 120}};
  const std::string first = startJob(*c, request);
  // The first is taken by the one worker; the second waits; the third finds the queue full.
  for (int i = 0; i < 500 && bodyOf(c->Get(("/api/jobs/" + first).c_str()))["state"] == "queued"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const std::string second = startJob(*c, request);
  EXPECT_EQ(bodyOf(c->Get(("/api/jobs/" + second).c_str()))["state"], "queued");
  const auto refused = postJson(*c, "/api/jobs", request);
  EXPECT_EQ(refused->status, 503) << refused->body;
  // A queued job cancelled ends at once, without a solution.
  EXPECT_EQ(bodyOf(c->Post(("/api/jobs/" + second + "/cancel").c_str()))["state"], "cancelled");
  EXPECT_EQ(c->Get(("/api/jobs/" + second + "/solution").c_str())->status, 409);
  c->Post(("/api/jobs/" + first + "/cancel").c_str());
  EXPECT_EQ(waitForJob(*c, first)["state"], "cancelled");
  EXPECT_EQ(c->Get(("/api/jobs/" + first + "/solution").c_str())->status, 200);
}

TEST(ServerJobs, StoppingTheServerEndsRunningJobsWithTheirBestWritten) {
  TempDir results;
  server::ServerOptions o;
  o.resultsDir = results.path();
  RunningServer s(o);
  auto c = s.client();
  const std::string problem = generated(*c, "B", 25);
  const std::string id = startJob(*c, {{"problem", problem}, {"algorithm", "hybrid"}, {"time_limit", 120}});
  readStream(*c, "/api/jobs/" + id + "/events", [](const std::vector<StreamedEvent>& events) {
    return !events.empty() && events.back().name == "progress";
  });
  s.stop();  // what SIGTERM does in `sbcorla serve`
  const auto file = results.path() / (id + ".json");
  ASSERT_TRUE(std::filesystem::exists(file));
  const ValidationReport report = checkSolution(generateApplication(Application::B, 25, 1), readSolutionFile(file));
  EXPECT_TRUE(report.valid()) << dump(report);
}

TEST(ServerJobs, AClientThatHangsUpMidStreamLeavesNoStreamOpen) {
  RunningServer s;
  auto c = s.client();
  const std::string problem = generated(*c, "A", 25);
  const std::string id = startJob(*c, {{"problem", problem}, {"algorithm", "hybrid"}, {"time_limit", 120}});
  for (int i = 0; i < 5; ++i) {
    auto other = s.client();
    readStream(*other, "/api/jobs/" + id + "/events",
               [](const std::vector<StreamedEvent>& events) { return !events.empty(); });
  }
  // Each stream notices its client has gone at its next write (at most a second later).
  std::size_t open = 1;
  for (int i = 0; i < 100 && open > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    open = bodyOf(c->Get("/api/health"))["streams"];
  }
  EXPECT_EQ(open, 0u);
  c->Post(("/api/jobs/" + id + "/cancel").c_str());
  EXPECT_EQ(waitForJob(*c, id)["state"], "cancelled");
}

}  // namespace
}  // namespace sbcorla::test
