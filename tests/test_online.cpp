// The online session: repair after each event keeps what is still valid and never plans
// with a robot that left; accommodation's estimates follow the hand-worked formula and
// move plans away from what fails; improvement only publishes plans that come first.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/online/online_session.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/util/random.hpp"
#include "support/fixtures.hpp"

namespace sbcorla {
namespace {

using test::dissertation;

OnlineEvent leave(const std::string& id) {
  OnlineEvent e;
  e.kind = OnlineEvent::Kind::Leave;
  e.robotId = id;
  return e;
}

OnlineEvent sensor(OnlineEvent::Kind kind, const std::string& robot, const std::string& name) {
  OnlineEvent e;
  e.kind = kind;
  e.robotId = robot;
  e.sensor = name;
  return e;
}

OnlineEvent join(const std::string& id, std::vector<std::string> sensors, std::string type = {}) {
  OnlineEvent e;
  e.kind = OnlineEvent::Kind::Join;
  e.robot = {id, std::move(sensors), std::move(type), {}};
  return e;
}

OnlineParams quiet() {
  OnlineParams p;
  p.improveAlgo = "ca";
  p.improveParams = {{"trials", 100}};
  return p;
}

std::set<std::string> robotsIn(const Problem& p, const TeamSolution& s) {
  std::set<std::string> ids;
  for (const auto& n : s.nodes) {
    ids.insert(p.team.robot(n.robot).id);
    if (n.about != kNoId) ids.insert(p.team.robot(n.about).id);
  }
  return ids;
}

void expectValid(const OnlineSession& s) {
  const auto report = validate(s.problem(), s.plan().solution);
  ASSERT_TRUE(report.valid()) << test::dump(report);
  EXPECT_EQ(computeFigures(s.problem(), s.plan().solution).assigned, s.plan().figures.assigned);
}

TEST(Online, StartsWithAValidPlanThatServesTheDissertationTeam) {
  OnlineSession s(dissertation(), quiet());
  EXPECT_EQ(s.plan().version, 1U);
  EXPECT_EQ(s.plan().cause, "start");
  expectValid(s);
  EXPECT_EQ(s.plan().figures.assigned.size(), 5U);
}

TEST(Online, ALeaverNeverAppearsAgainAndRobotsItDidNotHelpKeepTheirFlows) {
  OnlineSession s(dissertation(), quiet());
  const Problem before = s.problem();
  const TeamSolution old = s.plan().solution;
  const auto& v = s.apply(leave("r5"));
  EXPECT_EQ(v.version, 2U);
  EXPECT_EQ(v.cause, "leave r5");
  expectValid(s);
  EXPECT_FALSE(robotsIn(s.problem(), v.solution).contains("r5"));
  EXPECT_FALSE(s.problem().team.findRobot("r5"));
  // Robots whose goal closure did not draw on r5 keep exactly their flow.
  for (const std::string id : {"r1", "r2", "r3", "r4"}) {
    const RobotId r = *before.team.findRobot(id);
    bool drewOnR5 = false;
    for (auto n : goalClosure(old, r)) drewOnR5 = drewOnR5 || before.team.robot(old.nodes[n].robot).id == "r5";
    const bool changed =
        std::find(v.change.robotsChanged.begin(), v.change.robotsChanged.end(), id) != v.change.robotsChanged.end();
    if (drewOnR5) continue;
    EXPECT_FALSE(changed) << id;
    EXPECT_EQ(flowSignature(before, old, r), flowSignature(s.problem(), v.solution, *s.problem().team.findRobot(id)));
  }
  EXPECT_TRUE(std::find(v.change.robotsChanged.begin(), v.change.robotsChanged.end(), "r5") !=
              v.change.robotsChanged.end());
}

TEST(Online, ASensorThatFailsIsNotUsedUntilRepaired) {
  OnlineSession s(dissertation(), quiet());
  const auto& v = s.apply(sensor(OnlineEvent::Kind::SensorFailed, "r3", "gps"));
  expectValid(s);
  const RobotId r3 = *s.problem().team.findRobot("r3");
  EXPECT_EQ(s.problem().team.robot(r3).type, "5-without-gps");
  for (const auto& n : v.solution.nodes)
    if (n.robot == r3) {
      EXPECT_NE(s.problem().team.schema(n.schema).name, "ps1_gps");
    }
  s.apply(sensor(OnlineEvent::Kind::SensorRepaired, "r3", "gps"));
  expectValid(s);
  EXPECT_EQ(s.problem().team.robot(*s.problem().team.findRobot("r3")).type, "5");
  EXPECT_EQ(s.plan().figures.assigned.size(), 5U);
}

TEST(Online, ANewcomerIsServedAndNobodyElseChanges) {
  OnlineSession s(dissertation(), quiet());
  const auto& v = s.apply(join("r6", {"gps", "comm"}, "5"));
  expectValid(s);
  EXPECT_EQ(v.figures.assigned.size(), 6U);
  EXPECT_EQ(v.change.robotsChanged, std::vector<std::string>{"r6"});
  EXPECT_EQ(v.robotsKept, 5U);
}

TEST(Online, ATaskChangeReplansForTheNewTypes) {
  OnlineSession s(dissertation(), quiet());
  OnlineEvent e;
  e.kind = OnlineEvent::Kind::Task;
  e.required = {"f1", "f5"};
  const auto& v = s.apply(e);
  expectValid(s);
  EXPECT_EQ(s.problem().task.required.size(), 2U);
  EXPECT_EQ(v.figures.assigned.size(), 5U);  // ms turns f1 and f4 (ps2, every robot) into f5
}

TEST(Online, BadEventsAreRefusedAndLeaveTheSessionUnchanged) {
  OnlineSession s(dissertation(), quiet());
  const auto version = s.plan().version;
  EXPECT_THROW(s.apply(leave("r9")), std::invalid_argument);
  EXPECT_THROW(s.apply(sensor(OnlineEvent::Kind::SensorFailed, "r1", "gps")), std::invalid_argument);    // r1 has none
  EXPECT_THROW(s.apply(sensor(OnlineEvent::Kind::SensorFailed, "r1", "sonar")), std::invalid_argument);  // unknown
  EXPECT_THROW(s.apply(join("r1", {"comm"})), std::invalid_argument);                                    // id taken
  EXPECT_THROW(s.apply(join("r7", {"comm"}, "5")), std::invalid_argument);  // type 5 has other sensors
  OnlineEvent o;
  o.kind = OnlineEvent::Kind::Outcomes;
  o.outcomes = {{0, "", "", true}, {999, "", "", false}};
  EXPECT_THROW(s.apply(o), std::invalid_argument);
  EXPECT_TRUE(s.accommodation().evidence().empty());  // the good first outcome was not recorded either
  EXPECT_EQ(s.plan().version, version);
  EXPECT_EQ(s.problem().team.robotCount(), 5U);
}

TEST(Online, EventsReadFromJsonNameWhatIsWrong) {
  const auto e =
      eventFromJson(nlohmann::json::parse(R"({"event":"join","robot":{"id":"r6","sensors":["gps","comm"]}})"));
  EXPECT_EQ(e.kind, OnlineEvent::Kind::Join);
  EXPECT_EQ(eventToJson(e), nlohmann::json::parse(R"({"event":"join","robot":{"id":"r6","sensors":["gps","comm"]}})"));
  const auto o =
      eventFromJson(nlohmann::json::parse(R"({"event":"outcomes","plan":3,"outcomes":[{"node":"n4","ok":false}]})"));
  ASSERT_EQ(o.outcomes.size(), 1U);
  EXPECT_EQ(o.outcomes[0].node, 4U);
  EXPECT_EQ(eventFromJson(eventToJson(o)).outcomes[0].node, 4U);
  const auto message = [](const char* text) {
    try {
      eventFromJson(nlohmann::json::parse(text));
    } catch (const std::invalid_argument& ex) {
      return std::string(ex.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"event":"fly"})"),
            "event: unknown event 'fly' (join, leave, sensor_failed, sensor_repaired, task, outcomes)");
  EXPECT_EQ(message(R"({"event":"leave"})"), "event: 'leave': missing 'robot'");
  EXPECT_EQ(message(R"({"event":"leave","robot":"r1","x":1})"), "event: 'leave': unknown field 'x'");
  EXPECT_EQ(message(R"({"event":"outcomes","outcomes":[{"node":"m4","ok":true}]})"),
            "event: 'outcomes': outcome 'node' must be a node name n<index> or an index");
  EXPECT_EQ(message(R"({"event":"task","requires":["f1"],"min_success":2})"),
            "event: 'task': 'min_success' must be in [0, 1]");
}

TEST(Online, EstimatesFollowTheHandWorkedShrinkage) {
  // k = 10, ps1_gps declared 0.99. r3 fails 20 times; r4 (same type "5") has no record:
  //   r3: type without r3 = 0.99, robot = (10 * 0.99 + 0) / (10 + 20) = 0.33
  //   r4: type without r4 = (10 * 0.99 + 0) / (10 + 20) = 0.33, robot = (10 * 0.33) / 10 = 0.33
  // then r4 succeeds 10 times: r4 = (10 * 0.33 + 10) / 20 = 0.665.
  OnlineSession s(dissertation(), quiet());
  OnlineEvent o;
  o.kind = OnlineEvent::Kind::Outcomes;
  for (int i = 0; i < 20; ++i) o.outcomes.push_back({std::nullopt, "r3", "ps1_gps", false});
  s.apply(o);
  const Problem& p = s.problem();
  const SchemaId gps = *p.team.findSchema("ps1_gps");
  EXPECT_NEAR(s.accommodation().posteriorMean(p, *p.team.findRobot("r3"), gps), 0.33, 1e-12);
  EXPECT_NEAR(s.accommodation().posteriorMean(p, *p.team.findRobot("r4"), gps), 0.33, 1e-12);
  // Planned with optimism 1: mean + sqrt(mean (1 - mean) / (k + own trials + 1)), under 0.99.
  const double r3 = 0.33 + std::sqrt(0.33 * 0.67 / 31), r4 = 0.33 + std::sqrt(0.33 * 0.67 / 11);
  EXPECT_NEAR(s.accommodation().estimate(p, *p.team.findRobot("r3"), gps), r3, 1e-12);
  EXPECT_NEAR(s.accommodation().estimate(p, *p.team.findRobot("r4"), gps), r4, 1e-12);
  EXPECT_NEAR(p.estimates.of(p.team, *p.team.findRobot("r4"), gps), r4, 1e-12);
  o.outcomes.assign(10, {std::nullopt, "r4", "ps1_gps", true});
  s.apply(o);
  const Problem& q = s.problem();
  EXPECT_NEAR(s.accommodation().posteriorMean(q, *q.team.findRobot("r4"), gps), 0.665, 1e-12);
  EXPECT_NEAR(s.accommodation().estimate(q, *q.team.findRobot("r4"), gps), 0.665 + std::sqrt(0.665 * 0.335 / 21),
              1e-12);
  // A schema with no evidence keeps its declared success.
  EXPECT_DOUBLE_EQ(s.accommodation().estimate(s.problem(), 0, *s.problem().team.findSchema("ms")), 0.99);
}

TEST(Online, UnderMinSuccessAFailingSchemaIsReplacedAsSoonAsItIsDistrusted) {
  Problem problem = dissertation();
  problem.task.minSuccess = 0.9;
  OnlineSession s(problem, quiet());
  expectValid(s);
  const auto uses = [&](const std::string& robot, const std::string& schema) {
    const Problem& p = s.problem();
    for (const auto& n : s.plan().solution.nodes)
      if (p.team.robot(n.robot).id == robot && p.team.schema(n.schema).name == schema) return true;
    return false;
  };
  ASSERT_TRUE(uses("r5", "ps1_laser"));  // r5's own position: the laser, declared 0.97
  OnlineEvent o;
  o.kind = OnlineEvent::Kind::Outcomes;
  o.outcomes.assign(30, {std::nullopt, "r5", "ps1_laser", false});
  const auto& v = s.apply(o);
  expectValid(s);
  EXPECT_EQ(v.cause, "outcomes (30)");
  EXPECT_FALSE(uses("r5", "ps1_laser"));
  for (RobotId r : v.figures.assigned) EXPECT_GE(closureSuccess(s.problem(), v.solution, r), 0.9);
}

TEST(Online, RandomEventsOnTwentyFiveRobotsAlwaysGiveValidPlansWithoutLeavers) {
  const Problem start = generateApplication(Application::A, 25, 7);
  OnlineSession s(start, quiet());
  Rng rng(11);
  std::vector<OnlineRobot> gone;
  std::set<std::string> absent;
  std::uint64_t version = s.plan().version;
  int next = 1000;
  for (int i = 0; i < 300; ++i) {
    const auto& robots = s.state().robots();
    const auto pick = [&] { return robots[rng.below(robots.size())]; };
    OnlineEvent e;
    const auto roll = rng.below(10);
    if (roll < 3 && robots.size() > 3) {
      const OnlineRobot r = pick();
      e = leave(r.id);
      gone.push_back(r);
    } else if (roll < 6) {
      const OnlineRobot like = gone.empty() ? pick() : gone[rng.below(gone.size())];
      e = join("x" + std::to_string(next++), like.sensors, like.typeLabel);
    } else {
      const OnlineRobot r = pick();
      const std::string name = r.sensors[rng.below(r.sensors.size())];
      e = sensor(r.failed.contains(name) ? OnlineEvent::Kind::SensorRepaired : OnlineEvent::Kind::SensorFailed, r.id,
                 name);
    }
    if (e.kind == OnlineEvent::Kind::Leave) absent.insert(e.robotId);
    const auto& v = s.apply(e);
    ASSERT_EQ(v.version, ++version);
    ASSERT_NO_FATAL_FAILURE(expectValid(s)) << "after event " << i << ": " << describe(e);
    for (const auto& id : robotsIn(s.problem(), v.solution)) ASSERT_FALSE(absent.contains(id)) << id;
  }
}

TEST(Online, KeptPotentialSolutionsAndTheChangeOfAllFlowsAtOnceChangeNoPlan) {
  // The session keeps the potential solutions across repairs and computes every robot's
  // flow of a plan in one pass: the same plans and changes as listing them at every event
  // and comparing flowSignature robot by robot, over joins, leaves, sensors and task changes.
  const Problem start = generateApplication(Application::B, 25, 5);
  OnlineParams uncached = quiet();
  uncached.cachePotentials = false;
  OnlineSession cached(start, quiet()), fresh(start, uncached);
  ASSERT_EQ(cached.plan().solution.nodes, fresh.plan().solution.nodes);
  std::vector<std::string> required;
  for (TypeId t : start.task.required) required.push_back(start.team.infoType(t).name);
  Rng rng(23);
  std::vector<OnlineRobot> gone;
  int next = 1;
  for (int i = 0; i < 120; ++i) {
    const Problem before = cached.problem();
    const TeamSolution old = cached.plan().solution;
    const auto& robots = cached.state().robots();
    const auto pick = [&] { return robots[rng.below(robots.size())]; };
    OnlineEvent e;
    const auto roll = rng.below(10);
    if (i == 40 || i == 80) {
      e.kind = OnlineEvent::Kind::Task;
      e.required = i == 40 ? std::vector<std::string>(required.begin(), required.begin() + 1) : required;
    } else if (roll < 3 && robots.size() > 12) {
      const OnlineRobot r = pick();
      e = leave(r.id);
      gone.push_back(r);
    } else if (roll < 6) {
      const OnlineRobot like = gone.empty() ? pick() : gone[rng.below(gone.size())];
      e = join("y" + std::to_string(next++), like.sensors, like.typeLabel);
    } else {
      const OnlineRobot r = pick();
      const std::string name = r.sensors[rng.below(r.sensors.size())];
      e = sensor(r.failed.contains(name) ? OnlineEvent::Kind::SensorRepaired : OnlineEvent::Kind::SensorFailed, r.id,
                 name);
    }
    const auto& a = cached.apply(e);
    const auto& b = fresh.apply(e);
    ASSERT_EQ(a.solution.nodes, b.solution.nodes) << "after event " << i << ": " << describe(e);
    ASSERT_EQ(a.solution.edges, b.solution.edges) << "after event " << i << ": " << describe(e);
    ASSERT_EQ(a.change.robotsChanged, b.change.robotsChanged);
    // robotsChanged as flowSignature tells it, robot by robot.
    const Problem& after = cached.problem();
    std::set<std::string> ids;
    for (const Problem* p : {&before, &after})
      for (const Robot& r : p->team.robots()) ids.insert(r.id);
    std::vector<std::string> changed;
    for (const auto& id : ids) {
      const auto ra = before.team.findRobot(id), rb = after.team.findRobot(id);
      const std::string fa = ra ? flowSignature(before, old, *ra) : std::string();
      const std::string fb = rb ? flowSignature(after, a.solution, *rb) : std::string();
      if ((!fa.empty() || !fb.empty()) && fa != fb) changed.push_back(id);
    }
    ASSERT_EQ(a.change.robotsChanged, changed) << "after event " << i << ": " << describe(e);
  }
}

TEST(Online, ImprovementPublishesOnlyPlansThatComeFirst) {
  const Problem start = generateApplication(Application::C, 12, 3);
  OnlineParams params = quiet();
  params.improveParams = {{"trials", 300}};
  OnlineSession s(start, params);
  s.apply(leave(s.state().robots().front().id));
  std::vector<PlanVersion> seen{s.plan()};
  const auto count = s.improve(Termination{}, [&](const PlanVersion& v) { seen.push_back(v); });
  EXPECT_EQ(count + 1, seen.size());
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_TRUE(s.precedes(seen[i].figures, 0, seen[i - 1].figures, 0)) << i;
    EXPECT_TRUE(validate(s.problem(), seen[i].solution).valid());
    EXPECT_EQ(seen[i].version, seen[i - 1].version + 1);
    EXPECT_EQ(seen[i].source.rfind("improve:", 0), 0U);
  }
  // CA from scratch with the same budget is never better than what the session holds.
  CaParams ca;
  ca.trials = 300;
  const auto direct = CaSolver(ca).solve(s.problem(), Termination{});
  EXPECT_FALSE(isBetter(direct.figures, s.plan().figures));
}

/// Two robots that both localise by GPS; a valuation schema on r1 only evaluates positions
/// (f1), and a learning schema lets estimates of what produces f1 change.
Problem valuationTeam(bool withValuation, bool learnsPositions) {
  std::string text = R"(team:
  sensors: {gps: {cost: 1}, eye: {cost: 0}}
  info_types:
    f1: {about: self}
    q: {about: self}
  schemas:
    - {name: ps_gps, kind: perceptual, sensors: [gps], inputs: [], output: f1, cost: 1, success: 0.9}
)";
  if (withValuation) text += "    - {name: vs, kind: valuation, sensors: [eye], inputs: [f1], output: q, cost: 0}\n";
  text += learnsPositions ? "    - {name: ls, kind: learning, inputs: [f1], output: q, cost: 0}\n"
                          : "    - {name: ls, kind: learning, inputs: [q], output: q, cost: 0}\n";
  text += R"(  robots:
    - {id: r1, sensors: [gps, eye]}
    - {id: r2, sensors: [gps]}
task: {requires: [f1]}
)";
  auto parsed = parseTeamText(text, "valuation.yaml");
  return {std::move(parsed.team), *parsed.task};
}

TEST(Online, ValuationSchemasDecideWhoseOutcomesCountAndLearningSchemasWhatMayChange) {
  for (const bool withValuation : {false, true})
    for (const bool learns : {false, true}) {
      const Problem p = valuationTeam(withValuation, learns);
      Accommodation a;
      const SchemaId gps = *p.team.findSchema("ps_gps");
      const RobotId r1 = *p.team.findRobot("r1"), r2 = *p.team.findRobot("r2");
      // r1 carries the valuation schema (its eye): its outcomes always count; r2's only
      // when the team declares no valuation schema at all.
      EXPECT_TRUE(a.record(p, r1, gps, false));
      EXPECT_EQ(a.record(p, r2, gps, false), !withValuation);
      const double expected = learns ? (10 * 0.9 + 0) / (10 + 1) : 0.9;  // r1's own record; r2's is separate type
      EXPECT_NEAR(a.posteriorMean(p, r1, gps), expected, 1e-12) << withValuation << learns;
    }
}

TEST(Online, BadParametersAreRejected) {
  OnlineParams p;
  p.repairSeconds = 0;
  EXPECT_THROW(OnlineSession(dissertation(), p), std::invalid_argument);
  p = {};
  p.improveAlgo = "nope";
  EXPECT_THROW(OnlineSession(dissertation(), p), std::invalid_argument);
  p = {};
  p.accommodation.priorStrength = -1;
  EXPECT_THROW(OnlineSession(dissertation(), p), std::invalid_argument);
  p = {};
  p.changeWeight = std::nan("");
  EXPECT_THROW(OnlineSession(dissertation(), p), std::invalid_argument);
}

}  // namespace
}  // namespace sbcorla
