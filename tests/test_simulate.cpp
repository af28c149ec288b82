// The simulator (issue 19, item 4): scenario files with file:line errors, a hand-worked
// scenario on the dissertation team where accommodation learns to avoid a schema that
// never works and the declared-success planner does not, the oracle's belief, and the
// command's round trip.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <atomic>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "sbcorla/io/input_error.hpp"
#include "sbcorla/online/online_session.hpp"
#include "sbcorla/online/scenario.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"
#include "support/stop_at_poll.hpp"

namespace sbcorla {
namespace {

std::filesystem::path dissertationDir() { return test::sourceDir() / "examples" / "dissertation"; }

// r5 (type "4", laser + camera + comm) localises itself with ps1_laser, declared 0.97,
// which in truth never works; every other schema always works. r1 and r2 (comm only) are
// helped through r5's position, so without the laser only r3, r4 and r5 (its position
// derived from r3's) can be served under min_success 0.85. Two failures make r5's laser
// (10 * 0.97 + 0) / 12 = 0.81 and the plan routes around it (planned on the posterior mean:
// optimism 0; with the default 1 the laser gets the benefit of the doubt a little longer).
const char* kLaserNeverWorks = R"(team: team.yaml
task: task.yaml
min_success: 0.85
episodes: 8
seed: 3
optimism: 0
truth:
  - {schema: ps1_laser, type: "4", success: 0}
  - {schema: ps1_gps, success: 1}
  - {schema: ps2, success: 1}
  - {schema: ps3, success: 1}
  - {schema: ps4, success: 1}
  - {schema: ps5, success: 1}
  - {schema: ms, success: 1}
  - {schema: cs_own, success: 1}
  - {schema: cs_other, success: 1}
)";

Scenario laserNeverWorks() { return parseScenarioText(kLaserNeverWorks, "laser.yaml", dissertationDir()); }

std::string errorOf(const std::string& text) {
  try {
    parseScenarioText(text, "S.yaml", dissertationDir());
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

bool usesLaserOnR5(const Problem& p, const TeamSolution& s) {
  for (const auto& n : s.nodes)
    if (p.team.robot(n.robot).id == "r5" && p.team.schema(n.schema).name == "ps1_laser") return true;
  return false;
}

TEST(Simulate, ScenarioErrorsNameTheFileAndTheLine) {
  const std::string head = "team: team.yaml\ntask: task.yaml\n";
  EXPECT_EQ(errorOf(head + "episodes: 0\n"), "S.yaml:3:11: episodes must be in [1, 1000000]");
  EXPECT_EQ(errorOf(head + "forgetting: 1.3\n"), "S.yaml:3:13: forgetting must be in (0,1], got 1.3");
  EXPECT_EQ(errorOf(head + "forgetting: 0.9\n"), "no error");
  EXPECT_EQ(errorOf(head + "optimism: -1\n"), "S.yaml:3:11: optimism must be in [0, 100], got -1");
  EXPECT_EQ(errorOf(head + "colour: red\n").substr(0, 43), "S.yaml:3:1: scenario: unknown key 'colour' ");
  EXPECT_EQ(errorOf(head + "truth:\n  - {schema: warp, success: 0.5}\n"),
            "S.yaml:4:14: truth entry: unknown schema 'warp'");
  EXPECT_EQ(errorOf(head + "truth:\n  - {schema: ps5, success: 1.5}\n"),
            "S.yaml:4:28: truth entry: success must be in [0, 1]");
  EXPECT_EQ(errorOf(head + "truth:\n  - {schema: ps5, type: '4', robot: r5, success: 0.5}\n"),
            "S.yaml:4:37: truth entry: give 'type' or 'robot', not both");
  EXPECT_EQ(errorOf(head + "truth:\n  - {schema: ps5, type: '9', success: 0.5}\n"),
            "S.yaml:4:25: truth entry: no robot of type '9' in the team or joining it");
  EXPECT_EQ(errorOf(head + "truth:\n  - {schema: ps5, robot: r9, success: 0.5}\n"),
            "S.yaml:4:26: truth entry: no robot 'r9' in the team or joining it");
  EXPECT_EQ(errorOf(head + "truth:\n  - {schema: ps5, robot: r9, success: 0.5}\n"
                           "events:\n  - {episode: 2, event: join, robot: {id: r9, sensors: [comm]}}\n"),
            "no error");
  EXPECT_EQ(errorOf(head + "episodes: 5\nevents:\n  - {episode: 9, event: leave, robot: r1}\n"),
            "S.yaml:5:15: event: episode must be in [1, 5] (the episodes)");
  EXPECT_EQ(errorOf(head + "events:\n  - {episode: 1, event: leave, robot: r1, x: 2}\n"),
            "S.yaml:4:5: event: 'leave': unknown field 'x'");
  EXPECT_EQ(errorOf(head + "events:\n  - {episode: 1, event: fly}\n"),
            "S.yaml:4:5: event: unknown event 'fly' (join, leave, sensor_failed, sensor_repaired, task, outcomes)");
  EXPECT_EQ(errorOf("generate: {app: Q, robots: 5}\n"), "S.yaml:1:17: generate: app must be A, B, C or D, got 'Q'");
  EXPECT_EQ(errorOf("generate: {app: A, robots: 5}\nteam: team.yaml\n"),
            "S.yaml:1:11: give either 'generate' or 'team' (and 'task'), not both");
  // A team file that is not there is named with its path.
  const std::string missing = errorOf("team: nowhere.yaml\ntask: task.yaml\n");
  EXPECT_NE(missing.find("nowhere.yaml: cannot read file"), std::string::npos) << missing;
}

TEST(Simulate, TheFilesAScenarioNamesAreCheckedBeforeTheyAreRead) {
  // `team: /dev/zero` read without end, a FIFO waited for a writer, and a directory was
  // "file is empty": every file is opened without blocking and refused unless regular.
  const test::TempDir dir;
  const auto fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& team : {std::string("/dev/zero"), fifo.string(), dir.path().string()}) {
    const std::string e = errorOf("team: " + team + "\n");
    EXPECT_EQ(e.rfind(team + ": must be a regular file, got ", 0), 0U) << e;
  }
  EXPECT_NE(errorOf("team: /dev/zero\n").find("got a character device"), std::string::npos);
  EXPECT_NE(errorOf("team: " + fifo.string() + "\n").find("got a FIFO"), std::string::npos);
  EXPECT_NE(errorOf("team: " + dir.path().string() + "\n").find("got a directory"), std::string::npos);
  // The check sees each file, resolved against the scenario's folder, before it is read,
  // and may refuse it.
  const auto scenario = dir.write("s.yaml", "team: team.yaml\ntask: task.yaml\nepisodes: 2\n");
  for (const char* name : {"team.yaml", "task.yaml"}) dir.write(name, test::readText(dissertationDir() / name));
  std::vector<std::pair<std::string, std::filesystem::path>> seen;
  const Scenario sc = readScenario(scenario, [&](std::string_view key, const std::filesystem::path& path) {
    seen.emplace_back(key, path);
    EXPECT_TRUE(std::filesystem::exists(path)) << path;
  });
  ASSERT_EQ(seen.size(), 2U);
  EXPECT_EQ(seen[0], std::make_pair(std::string("team"), dir.path() / "team.yaml"));
  EXPECT_EQ(seen[1], std::make_pair(std::string("task"), dir.path() / "task.yaml"));
  EXPECT_EQ(sc.problem.team.robotCount(), 5U);
  EXPECT_THROW(readScenario(scenario,
                            [](std::string_view key, const std::filesystem::path& path) {
                              if (key == "task") throw InputError(path.string(), 0, 0, "refused");
                            }),
               InputError);
  for (const auto& bad : {dir.path(), fifo, std::filesystem::path("/dev/zero")}) {
    try {
      readScenario(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), bad.string());
      EXPECT_NE(e.message().find("must be a regular file"), std::string::npos) << e.what();
    }
  }
}

TEST(Simulate, ScenarioFieldsAreRead) {
  const Scenario sc = parseScenarioText(
      "generate: {app: A, robots: 6, seed: 2}\nmin_success: 0.8\nepisodes: 7\nseed: 9\nimprove_seconds: 0\n"
      "repair_seconds: 5\nprior_strength: 20\noptimism: 0.5\n"
      "events:\n  - {episode: 3, event: sensor_repaired, robot: r1, sensor: comm}\n"
      "  - {episode: 2, event: join, robot: {id: r9, sensors: [gps, comm]}}\n"
      "  - {episode: 2, event: task, requires: [f5], min_success: 0.7}\n",
      "gen.yaml", ".");
  EXPECT_EQ(sc.name, "gen");
  EXPECT_EQ(sc.problem.team.robotCount(), 6U);
  EXPECT_EQ(sc.problem.task.minSuccess, 0.8);
  EXPECT_EQ(sc.episodes, 7);
  EXPECT_EQ(sc.seed, 9U);
  EXPECT_EQ(sc.repairSeconds, 5);
  EXPECT_EQ(sc.accommodation.priorStrength, 20);
  EXPECT_EQ(sc.accommodation.optimism, 0.5);
  ASSERT_EQ(sc.events.size(), 3U);
  EXPECT_EQ(sc.events[0].episode, 2);  // ordered by episode, stable
  EXPECT_EQ(sc.events[0].event.kind, OnlineEvent::Kind::Join);
  EXPECT_EQ(sc.events[1].event.minSuccess, 0.7);
  EXPECT_EQ(sc.events[2].event.kind, OnlineEvent::Kind::SensorRepaired);
}

TEST(Simulate, TheShippedScenariosAreValid) {
  for (const char* app : {"A", "B", "C", "D"}) {
    const Scenario sc = readScenario(test::sourceDir() / "examples" / "online" / (std::string(app) + ".yaml"));
    EXPECT_EQ(sc.problem.team.robotCount(), 25U) << app;
    EXPECT_EQ(sc.episodes, 50) << app;
    EXPECT_EQ(sc.truth.size(), 1U) << app;
    EXPECT_EQ(sc.events.size(), 4U) << app;
    EXPECT_TRUE(sc.problem.task.minSuccess.has_value()) << app;
  }
}

TEST(Simulate, TrueSuccessTakesTheMostSpecificEntry) {
  Scenario sc = laserNeverWorks();
  sc.truth.push_back({"ps1_laser", "", "r5", 0.25});
  const Schema& laser = sc.problem.team.schema(*sc.problem.team.findSchema("ps1_laser"));
  const Schema& gps = sc.problem.team.schema(*sc.problem.team.findSchema("ps1_gps"));
  EXPECT_EQ(sc.trueSuccess(laser, "r5", "4"), 0.25);
  EXPECT_EQ(sc.trueSuccess(laser, "r6", "4"), 0.0);
  EXPECT_EQ(sc.trueSuccess(laser, "r6", "7"), 0.97);  // declared
  EXPECT_EQ(sc.trueSuccess(gps, "r3", "5"), 1.0);
}

TEST(Simulate, AccommodationLearnsToAvoidASchemaThatNeverWorksAndTheDeclaredPlannerDoesNot) {
  const Scenario sc = laserNeverWorks();
  const auto acc = simulate(sc, SimulationMode::Accommodation);
  const auto none = simulate(sc, SimulationMode::None);
  ASSERT_EQ(acc.size(), 8U);
  ASSERT_EQ(none.size(), 8U);
  // Episode 1: the same plan in both, believed to serve all five; r5, r1 and r2 fail.
  EXPECT_EQ(acc[0].served, 5U);
  EXPECT_EQ(acc[0].missionsSucceeded, 2U);
  EXPECT_EQ(none[0].missionsSucceeded, 2U);
  // Once the laser is distrusted the plan serves the three robots that can be served
  // without it under the declared success, and every one of their missions succeeds. The
  // schemas that always work gain estimates above their declared success; by episode 5
  // r1's and r2's flows through r5's derived position (declared 0.81, under the floor) pass
  // 0.85, and the session, which repairs after outcomes while a robot is not served, serves
  // all five with the optimum of cost 17.
  for (std::size_t e = 2; e < acc.size(); ++e) {
    const unsigned expected = e < 4 ? 3U : 5U;
    EXPECT_EQ(acc[e].served, expected) << "episode " << e + 1;
    EXPECT_EQ(acc[e].missionsSucceeded, expected) << "episode " << e + 1;
  }
  EXPECT_NEAR(acc.back().planCost, 17.0, 1e-9);
  // With the default optimism 1 the laser keeps the benefit of the doubt one episode longer,
  // and the session ends at the same optimum.
  Scenario optimistic = sc;
  optimistic.accommodation.optimism = 1;
  const auto opt = simulate(optimistic, SimulationMode::Accommodation);
  ASSERT_EQ(opt.size(), 8U);
  EXPECT_EQ(opt[2].served, 5U);
  EXPECT_EQ(opt[2].missionsSucceeded, 2U);
  EXPECT_EQ(opt[3].served, 3U);
  for (std::size_t e = 5; e < opt.size(); ++e) {
    EXPECT_EQ(opt[e].served, 5U) << "episode " << e + 1;
    EXPECT_EQ(opt[e].missionsSucceeded, 5U) << "episode " << e + 1;
    EXPECT_NEAR(opt[e].planCost, 17.0, 1e-9) << "episode " << e + 1;
  }
  // Without accommodation the plan never changes and keeps failing.
  for (const auto& r : none) {
    EXPECT_EQ(r.served, 5U);
    EXPECT_EQ(r.missionsSucceeded, 2U) << "episode " << r.episode;
    EXPECT_EQ(r.planVersion, none[0].planVersion);
    EXPECT_EQ(r.robotsChanged, r.episode == 1 ? 5U : 0U);
  }
}

TEST(Simulate, TheSameSeedGivesTheSameRows) {
  const Scenario sc = laserNeverWorks();
  Scenario other = sc;
  other.seed = 4;
  for (auto mode : {SimulationMode::Accommodation, SimulationMode::None, SimulationMode::Oracle}) {
    const auto a = simulate(sc, mode), b = simulate(sc, mode);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].served, b[i].served);
      EXPECT_EQ(a[i].missionsSucceeded, b[i].missionsSucceeded);
      EXPECT_EQ(a[i].planCost, b[i].planCost);
      EXPECT_EQ(a[i].robotsChanged, b[i].robotsChanged);
      EXPECT_EQ(a[i].planVersion, b[i].planVersion);
    }
  }
  // Draws depend on the seed: with declared 0.95-0.99 successes, 40 episodes of 5 robots
  // do not give the same missions under two seeds.
  Scenario declared = sc;
  declared.truth.clear();
  declared.episodes = 40;
  Scenario declared2 = declared;
  declared2.seed = 4;
  std::size_t same = 0;
  const auto x = simulate(declared, SimulationMode::None), y = simulate(declared2, SimulationMode::None);
  for (std::size_t i = 0; i < x.size(); ++i) same += x[i].missionsSucceeded == y[i].missionsSucceeded ? 1 : 0;
  EXPECT_LT(same, x.size());
}

TEST(Simulate, ATerminationStopsTheRunBeforeAnEpisodeWithTheRowsSoFar) {
  const Scenario sc = laserNeverWorks();
  const auto whole = simulate(sc, SimulationMode::Accommodation);
  ASSERT_EQ(whole.size(), 8U);
  // Polled once before each episode: stopping at the 4th poll leaves the first three.
  const test::PollCounter counter(4);
  Termination stop;
  stop.stopWhen(counter.predicate());
  const auto part = simulate(sc, SimulationMode::Accommodation, 0, stop);
  ASSERT_EQ(part.size(), 3U);
  for (std::size_t i = 0; i < part.size(); ++i) {
    EXPECT_EQ(part[i].episode, whole[i].episode);
    EXPECT_EQ(part[i].missionsSucceeded, whole[i].missionsSucceeded);
    EXPECT_EQ(part[i].planVersion, whole[i].planVersion);
  }
  const std::atomic<bool> cancelled{true};
  Termination before;
  before.cancelOn(&cancelled);
  EXPECT_TRUE(simulate(sc, SimulationMode::Oracle, 0, before).empty());
}

TEST(Simulate, TheOracleNeverUsesTheSchemaThatNeverWorks) {
  // Knowing the truth (every schema but r5's laser always works), every flow that avoids the
  // laser succeeds surely: the first repair serves r3, r4 and r5, the repair after the first
  // outcomes serves r1 and r2 as well (the optimum, cost 17), and every mission succeeds.
  const Scenario sc = laserNeverWorks();
  const auto oracle = simulate(sc, SimulationMode::Oracle);
  for (const auto& r : oracle) {
    const unsigned expected = r.episode == 1 ? 3U : 5U;
    EXPECT_EQ(r.served, expected) << "episode " << r.episode;
    EXPECT_EQ(r.missionsSucceeded, expected) << "episode " << r.episode;
  }
  EXPECT_NEAR(oracle.back().planCost, 17.0, 1e-9);
}

TEST(Simulate, ABeliefReplacesAccommodationsEstimates) {
  Problem p = test::dissertation();
  p.task.minSuccess = 0.9;
  OnlineParams params;
  params.improveAlgo = "ca";
  OnlineSession s(p, params);
  ASSERT_TRUE(usesLaserOnR5(s.problem(), s.plan().solution));
  const auto& v = s.setBelief([](const Problem& q) {
    SuccessEstimates e;
    const RobotId r5 = *q.team.findRobot("r5");
    e.set(r5, *q.team.findSchema("ps1_laser"), 0.01);
    return e;
  });
  EXPECT_EQ(v.cause, "belief");
  EXPECT_FALSE(usesLaserOnR5(s.problem(), v.solution));
  // The belief holds across events, and outcomes no longer change the estimates.
  OnlineEvent o;
  o.kind = OnlineEvent::Kind::Outcomes;
  o.outcomes.assign(20, {std::nullopt, "r3", "ps1_gps", false});
  s.apply(o);
  EXPECT_EQ(s.problem().estimates.overrides().size(), 1U);
  OnlineEvent join;
  join.kind = OnlineEvent::Kind::Join;
  join.robot = {"r6", {"gps", "comm"}, "5", {}};
  s.apply(join);
  EXPECT_FALSE(usesLaserOnR5(s.problem(), s.plan().solution));
  // Back to accommodation: r3's 20 failures count again.
  s.setBelief({});
  EXPECT_LT(s.problem().estimates.of(s.problem().team, *s.problem().team.findRobot("r3"),
                                     *s.problem().team.findSchema("ps1_gps")),
            0.9);
}

TEST(Simulate, CommandWritesTheCsvAndRefusesABadScenario) {
  const test::TempDir dir;
  std::string text = kLaserNeverWorks;
  text.replace(text.find("team: team.yaml"), 15, "team: " + (dissertationDir() / "team.yaml").string());
  text.replace(text.find("task: task.yaml"), 15, "task: " + (dissertationDir() / "task.yaml").string());
  const auto scenario = dir.write("s.yaml", text);
  const auto csv = dir.path() / "episodes.csv";
  const auto r = test::runCli({"simulate", "--scenario", scenario.string(), "--out", csv.string(), "--episodes", "4"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string content = test::readText(csv);
  EXPECT_EQ(content.substr(0, content.find('\n')),
            "mode,episode,robots,served,missions_succeeded,success_rate,plan_cost,replan_latency_ms,robots_changed,"
            "plan_version");
  EXPECT_EQ(std::count(content.begin(), content.end(), '\n'), 1 + 3 * 4);
  EXPECT_NE(content.find("\noracle,4,5,5,5,1.0000,"), std::string::npos) << content;
  EXPECT_NE(r.out.find("s: accommodation / oracle over the last 10 episodes: "), std::string::npos) << r.out;

  const auto bad = dir.write("bad.yaml", text + "episodes: 0\n");
  const auto csv2 = dir.path() / "bad.csv";
  const auto b = test::runCli({"simulate", "--scenario", bad.string(), "--out", csv2.string()});
  EXPECT_EQ(b.exitCode, 2);
  EXPECT_NE(b.err.find("bad.yaml:"), std::string::npos) << b.err;
  EXPECT_EQ(b.err.rfind("error: ", 0), 0U) << b.err;
  EXPECT_FALSE(std::filesystem::exists(csv2));
  const auto m = test::runCli({"simulate", "--scenario", scenario.string(), "--modes", "oracle,psychic"});
  EXPECT_EQ(m.exitCode, 2);
  EXPECT_NE(m.err.find("unknown mode 'psychic'"), std::string::npos) << m.err;
}

}  // namespace
}  // namespace sbcorla
