// The validator on hand-built solutions: valid ones accepted with hand-computed figures,
// and one test per rule of spec section 3 broken on purpose.

#include <gtest/gtest.h>

#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/model/validator.hpp"
#include "support/paths.hpp"
#include "support/solution_builder.hpp"

namespace sbcorla {
namespace {

using test::SolutionBuilder;

// Team of the spec with r2 added (conformance team4): r1, r2 comm only; r3 gps; r5 laser,
// camera. Costs: gps 2, laser 3, camera 2; ps1_gps 1, ps1_laser 1.5, ps3/ps4/ps5 1, cs 0.5.
class ValidatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    problem_ = readProblem(test::conformanceDir() / "team4.yaml", test::conformanceDir() / "task.yaml");
  }

  /// r5 by laser; r5 watches r1, computes its position and sends it; r3 by gps.
  /// Cost 1.5+3 + 1+2 + 1 + 0.5 + 0.5 + 1+2 = 12.5.
  struct Helped {
    std::uint32_t l5, w1, g1, s1, v1, p3;
  };
  Helped helpR1(SolutionBuilder& b) {
    Helped h{};
    h.l5 = b.node("r5", "ps1_laser");
    h.w1 = b.node("r5", "ps5", "", "r1");
    h.g1 = b.node("r5", "ps3", "", "r1");
    h.s1 = b.node("r5", "cs_other", "send", "r1");
    h.v1 = b.node("r1", "cs_other", "receive");
    h.p3 = b.node("r3", "ps1_gps");
    b.edge(h.l5, h.g1, "f1");
    b.edge(h.w1, h.g1, "f3");
    b.edge(h.g1, h.s1, "f2");
    b.edge(h.s1, h.v1, "f2");
    b.goal(h.v1, "r1", "f1");
    b.goal(h.l5, "r5", "f1");
    b.goal(h.p3, "r3", "f1");
    return h;
  }

  ValidationReport check(SolutionBuilder& b) { return validate(problem_, b.solution()); }

  static std::string dump(const ValidationReport& r) {
    std::string s;
    for (const auto& v : r.violations) s += "[" + std::string(ruleName(v.rule)) + "] " + v.message + "\n";
    return s;
  }

  void expectOnly(const ValidationReport& r, Rule rule) {
    EXPECT_FALSE(r.valid());
    EXPECT_TRUE(r.has(rule)) << dump(r);
  }

  Problem problem_;
};

TEST_F(ValidatorTest, EmptySolutionIsValidAndServesNobody) {
  SolutionBuilder b(problem_);
  const auto r = check(b);
  EXPECT_TRUE(r.valid()) << dump(r);
  EXPECT_TRUE(r.figures.assigned.empty());
  EXPECT_FALSE(r.figures.complete);
  EXPECT_DOUBLE_EQ(r.figures.cost, 0.0);
  EXPECT_DOUBLE_EQ(r.figures.successProbability, 1.0);
}

TEST_F(ValidatorTest, HelpedRobotIsValidWithHandComputedFigures) {
  SolutionBuilder b(problem_);
  helpR1(b);
  const auto r = check(b);
  EXPECT_TRUE(r.valid()) << dump(r);
  EXPECT_NEAR(r.figures.cost, 12.5, 1e-9);
  EXPECT_NEAR(r.figures.successProbability, 0.97 * 0.95 * 0.99 * 0.98 * 0.98 * 0.99, 1e-12);
  EXPECT_EQ(r.figures.assigned.size(), 3u);  // r1, r3, r5; r2 is not served
  EXPECT_FALSE(r.figures.complete);
}

TEST_F(ValidatorTest, SensorPaidOncePerRobotAndOutputFeedsManyEdges) {
  // r5 helps r1 and r2: one laser, one camera, l5 feeding three edges. 12.5 + 3 = 15.5.
  SolutionBuilder b(problem_);
  const auto h = helpR1(b);
  const auto w2 = b.node("r5", "ps5", "", "r2");
  const auto g2 = b.node("r5", "ps3", "", "r2");
  const auto s2 = b.node("r5", "cs_other", "send", "r2");
  const auto v2 = b.node("r2", "cs_other", "receive");
  b.edge(h.l5, g2, "f1");
  b.edge(w2, g2, "f3");
  b.edge(g2, s2, "f2");
  b.edge(s2, v2, "f2");
  b.goal(v2, "r2", "f1");
  const auto r = check(b);
  EXPECT_TRUE(r.valid()) << dump(r);
  EXPECT_NEAR(r.figures.cost, 15.5, 1e-9);
  EXPECT_TRUE(r.figures.complete);
}

TEST_F(ValidatorTest, OwnPositionReceivedAsTeammatePositionIsValid) {
  // r3 sends its own f1 (arrives at r5 as f2 about r3); r5 watches r3 and computes its own f1.
  SolutionBuilder b(problem_);
  const auto p3 = b.node("r3", "ps1_gps");
  const auto o3 = b.node("r3", "cs_own", "send");
  const auto i5 = b.node("r5", "cs_own", "receive", "r3");
  const auto w3 = b.node("r5", "ps5", "", "r3");
  const auto d5 = b.node("r5", "ps4", "", "r3");
  b.edge(p3, o3, "f1");
  b.edge(o3, i5, "f1");
  b.edge(i5, d5, "f2");
  b.edge(w3, d5, "f3");
  b.goal(d5, "r5", "f1");
  b.goal(p3, "r3", "f1");
  const auto r = check(b);
  EXPECT_TRUE(r.valid()) << dump(r);
  EXPECT_NEAR(r.figures.cost, 3 + 0.5 + 0.5 + 3 + 1, 1e-9);
}

TEST_F(ValidatorTest, Cycle) {
  SolutionBuilder b(problem_);
  const auto w1 = b.node("r5", "ps5", "", "r1");
  const auto d5 = b.node("r5", "ps4", "", "r1");
  const auto g5 = b.node("r5", "ps3", "", "r1");
  b.edge(g5, d5, "f2");
  b.edge(d5, g5, "f1");
  b.edge(w1, g5, "f3");
  b.edge(w1, d5, "f3");
  b.goal(d5, "r5", "f1");
  const auto r = check(b);
  expectOnly(r, Rule::Cycle);
  EXPECT_EQ(r.violations.size(), 1u) << dump(r);
}

TEST_F(ValidatorTest, DoubleFeed) {
  SolutionBuilder b(problem_);
  const auto h = helpR1(b);
  b.edge(h.l5, h.g1, "f1");
  expectOnly(check(b), Rule::Feed);
}

TEST_F(ValidatorTest, UnfedInput) {
  SolutionBuilder b(problem_);
  helpR1(b);
  b.solution().edges.erase(b.solution().edges.begin());  // l5 -> g1
  const auto r = check(b);
  expectOnly(r, Rule::Feed);
}

TEST_F(ValidatorTest, ReceiveNodeWithoutLink) {
  SolutionBuilder b(problem_);
  const auto v1 = b.node("r1", "cs_other", "receive");
  b.goal(v1, "r1", "f1");
  expectOnly(check(b), Rule::Feed);
}

TEST_F(ValidatorTest, WrongSubjectOnLocalEdge) {
  // ps5 watches r3, but ps3 computes r1's position.
  SolutionBuilder b(problem_);
  const auto h = helpR1(b);
  b.solution().nodes[h.w1].about = *problem_.team.findRobot("r3");
  expectOnly(check(b), Rule::Subject);
}

TEST_F(ValidatorTest, SubjectLaunderingAcrossThreeRobots) {
  // r3's position reaches r1 as "r3's position", r1 passes it on; r5 must not take it as its own.
  SolutionBuilder b(problem_);
  const auto a = b.node("r3", "ps1_gps");
  const auto s = b.node("r3", "cs_own", "send");
  const auto c = b.node("r1", "cs_own", "receive", "r3");
  const auto d = b.node("r1", "cs_other", "send", "r3");
  const auto e = b.node("r5", "cs_other", "receive");
  b.edge(a, s, "f1");
  b.goal(a, "r3", "f1");
  b.edge(s, c, "f1");
  b.edge(c, d, "f2");
  b.edge(d, e, "f2");
  b.goal(e, "r5", "f1");
  const auto r = check(b);
  expectOnly(r, Rule::Subject);
  EXPECT_EQ(r.violations.size(), 1u) << dump(r);
}

TEST_F(ValidatorTest, ReceivedTeammatePositionMustNameTheSender) {
  SolutionBuilder b(problem_);
  const auto p3 = b.node("r3", "ps1_gps");
  const auto o3 = b.node("r3", "cs_own", "send");
  const auto i5 = b.node("r5", "cs_own", "receive", "r1");  // it is r3's position
  const auto w1 = b.node("r5", "ps5", "", "r1");
  const auto d5 = b.node("r5", "ps4", "", "r1");
  b.edge(p3, o3, "f1");
  b.edge(o3, i5, "f1");
  b.edge(i5, d5, "f2");
  b.edge(w1, d5, "f3");
  b.goal(d5, "r5", "f1");
  b.goal(p3, "r3", "f1");
  expectOnly(check(b), Rule::Subject);
}

TEST_F(ValidatorTest, AboutMissingOnRelationalInstance) {
  SolutionBuilder b(problem_);
  const auto h = helpR1(b);
  b.solution().nodes[h.g1].about = kNoId;
  expectOnly(check(b), Rule::About);
}

TEST_F(ValidatorTest, AboutOwnRobot) {
  SolutionBuilder b(problem_);
  const auto h = helpR1(b);
  b.solution().nodes[h.w1].about = *problem_.team.findRobot("r5");
  expectOnly(check(b), Rule::About);
}

TEST_F(ValidatorTest, AboutOnNonRelationalInstance) {
  SolutionBuilder b(problem_);
  const auto h = helpR1(b);
  b.solution().nodes[h.p3].about = *problem_.team.findRobot("r1");
  expectOnly(check(b), Rule::About);
}

TEST_F(ValidatorTest, AboutOnReceiveOfSelfType) {
  SolutionBuilder b(problem_);
  const auto h = helpR1(b);
  b.solution().nodes[h.v1].about = *problem_.team.findRobot("r5");
  expectOnly(check(b), Rule::About);
}

TEST_F(ValidatorTest, MaxSubteam) {
  auto p = readProblem(test::conformanceDir() / "team4_tight.yaml", test::conformanceDir() / "task.yaml");
  SolutionBuilder b(p);
  // r1 <- r5 <- r3: three robots for r1's goal, max_subteam 2.
  const auto p3 = b.node("r3", "ps1_gps");
  const auto o3 = b.node("r3", "cs_own", "send");
  const auto i5 = b.node("r5", "cs_own", "receive", "r3");
  const auto w3 = b.node("r5", "ps5", "", "r3");
  const auto d5 = b.node("r5", "ps4", "", "r3");
  const auto w1 = b.node("r5", "ps5", "", "r1");
  const auto g1 = b.node("r5", "ps3", "", "r1");
  const auto s1 = b.node("r5", "cs_other", "send", "r1");
  const auto v1 = b.node("r1", "cs_other", "receive");
  b.edge(p3, o3, "f1");
  b.edge(o3, i5, "f1");
  b.edge(i5, d5, "f2");
  b.edge(w3, d5, "f3");
  b.edge(d5, g1, "f1");
  b.edge(w1, g1, "f3");
  b.edge(g1, s1, "f2");
  b.edge(s1, v1, "f2");
  b.goal(v1, "r1", "f1");
  b.goal(d5, "r5", "f1");
  b.goal(p3, "r3", "f1");
  const auto r = validate(p, b.solution());
  expectOnly(r, Rule::Mss);
  EXPECT_EQ(r.violations.size(), 1u) << dump(r);  // r5's goal draws on 2 robots: fine
}

TEST_F(ValidatorTest, MaxHelp) {
  auto p = readProblem(test::conformanceDir() / "team4_tight.yaml", test::conformanceDir() / "task.yaml");
  SolutionBuilder b(p);
  const auto l5 = b.node("r5", "ps1_laser");
  b.goal(l5, "r5", "f1");
  for (const char* who : {"r1", "r2"}) {
    const auto w = b.node("r5", "ps5", "", who);
    const auto g = b.node("r5", "ps3", "", who);
    const auto s = b.node("r5", "cs_other", "send", who);
    const auto v = b.node(who, "cs_other", "receive");
    b.edge(l5, g, "f1");
    b.edge(w, g, "f3");
    b.edge(g, s, "f2");
    b.edge(s, v, "f2");
    b.goal(v, who, "f1");
  }
  const auto r = validate(p, b.solution());
  expectOnly(r, Rule::Mth);
  EXPECT_EQ(r.violations.size(), 1u) << dump(r);
}

TEST_F(ValidatorTest, IdleNode) {
  SolutionBuilder b(problem_);
  const auto h = helpR1(b);
  const auto x = b.node("r3", "cs_own", "send");
  b.edge(h.p3, x, "f1");
  expectOnly(check(b), Rule::Idle);
}

TEST_F(ValidatorTest, GoalEdgeOfUnrequiredType) {
  SolutionBuilder b(problem_);
  helpR1(b);
  const auto w3 = b.node("r5", "ps5", "", "r3");
  b.goal(w3, "r5", "f3");
  expectOnly(check(b), Rule::Goal);
}

TEST_F(ValidatorTest, GoalEdgeFromAnotherRobot) {
  SolutionBuilder b(problem_);
  const auto p3 = b.node("r3", "ps1_gps");
  b.goal(p3, "r1", "f1");
  expectOnly(check(b), Rule::Goal);
}

TEST_F(ValidatorTest, GoalFedTwiceForOneType) {
  SolutionBuilder b(problem_);
  const auto l5 = b.node("r5", "ps1_laser");
  b.goal(l5, "r5", "f1");
  b.goal(l5, "r5", "f1");
  expectOnly(check(b), Rule::Goal);
}

TEST_F(ValidatorTest, GoalEdgeFromSendNode) {
  SolutionBuilder b(problem_);
  const auto p3 = b.node("r3", "ps1_gps");
  const auto o3 = b.node("r3", "cs_own", "send");
  b.edge(p3, o3, "f1");
  b.goal(o3, "r3", "f1");
  expectOnly(check(b), Rule::Goal);
}

TEST_F(ValidatorTest, EdgeCarriesATypeTheNodeDoesNotOutput) {
  SolutionBuilder b(problem_);
  helpR1(b);
  b.solution().edges[1].info = b.type("f1");  // w1 -> g1 said to carry f1
  expectOnly(check(b), Rule::Edge);
}

TEST_F(ValidatorTest, EdgeIntoANodeWithoutThatInput) {
  SolutionBuilder b(problem_);
  const auto w1 = b.node("r5", "ps5", "", "r1");
  const auto l5 = b.node("r5", "ps1_laser");
  b.edge(l5, w1, "f1");  // ps5 has no inputs
  b.goal(l5, "r5", "f1");
  expectOnly(check(b), Rule::Edge);
}

TEST_F(ValidatorTest, EdgeOutOfAGoal) {
  SolutionBuilder b(problem_);
  const auto l5 = b.node("r5", "ps1_laser");
  b.goal(l5, "r5", "f1");
  b.solution().connect(NodeRef::goal(*problem_.team.findRobot("r5")), NodeRef::instance(l5), b.type("f1"));
  expectOnly(check(b), Rule::Edge);
}

TEST_F(ValidatorTest, LocalEdgeAcrossRobots) {
  SolutionBuilder b(problem_);
  const auto p3 = b.node("r3", "ps1_gps");
  const auto g5 = b.node("r5", "ps3", "", "r1");
  const auto w1 = b.node("r5", "ps5", "", "r1");
  const auto s1 = b.node("r5", "cs_other", "send", "r1");
  const auto v1 = b.node("r1", "cs_other", "receive");
  b.edge(p3, g5, "f1");  // r3 -> r5 without communication
  b.edge(w1, g5, "f3");
  b.edge(g5, s1, "f2");
  b.edge(s1, v1, "f2");
  b.goal(v1, "r1", "f1");
  b.goal(p3, "r3", "f1");
  expectOnly(check(b), Rule::Edge);
}

TEST_F(ValidatorTest, LinkBetweenDifferentSchemas) {
  SolutionBuilder b(problem_);
  const auto p3 = b.node("r3", "ps1_gps");
  const auto o3 = b.node("r3", "cs_own", "send");
  const auto v1 = b.node("r1", "cs_other", "receive");
  b.edge(p3, o3, "f1");
  b.edge(o3, v1, "f1");
  b.goal(v1, "r1", "f1");
  b.goal(p3, "r3", "f1");
  expectOnly(check(b), Rule::Link);
}

TEST_F(ValidatorTest, LinkWithinOneRobot) {
  SolutionBuilder b(problem_);
  const auto w1 = b.node("r5", "ps5", "", "r1");
  const auto l5 = b.node("r5", "ps1_laser");
  const auto g1 = b.node("r5", "ps3", "", "r1");
  const auto s = b.node("r5", "cs_other", "send", "r1");
  const auto v = b.node("r5", "cs_other", "receive");
  b.edge(l5, g1, "f1");
  b.edge(w1, g1, "f3");
  b.edge(g1, s, "f2");
  b.edge(s, v, "f2");
  b.goal(v, "r5", "f1");
  expectOnly(check(b), Rule::Link);
}

TEST_F(ValidatorTest, ReceiveFedByALocalEdge) {
  SolutionBuilder b(problem_);
  const auto l5 = b.node("r5", "ps1_laser");
  const auto v = b.node("r5", "cs_own", "receive", "r1");
  const auto w1 = b.node("r5", "ps5", "", "r1");
  const auto d = b.node("r5", "ps4", "", "r1");
  b.edge(l5, v, "f1");
  b.edge(v, d, "f2");
  b.edge(w1, d, "f3");
  b.goal(d, "r5", "f1");
  expectOnly(check(b), Rule::Link);
}

TEST_F(ValidatorTest, MissingSensor) {
  SolutionBuilder b(problem_);
  const auto p1 = b.node("r1", "ps1_gps");
  b.goal(p1, "r1", "f1");
  const auto r = check(b);
  expectOnly(r, Rule::Sensor);
  EXPECT_EQ(r.violations.size(), 1u) << dump(r);
}

TEST_F(ValidatorTest, DuplicateInstance) {
  SolutionBuilder b(problem_);
  const auto a = b.node("r3", "ps1_gps");
  b.node("r3", "ps1_gps");
  b.goal(a, "r3", "f1");
  expectOnly(check(b), Rule::Instance);
}

TEST_F(ValidatorTest, CommunicationInstanceWithoutRole) {
  SolutionBuilder b(problem_);
  const auto h = helpR1(b);
  b.solution().nodes[h.s1].role = Role::None;
  expectOnly(check(b), Rule::Instance);
}

TEST_F(ValidatorTest, RoleOnNonCommunicationInstance) {
  SolutionBuilder b(problem_);
  const auto h = helpR1(b);
  b.solution().nodes[h.p3].role = Role::Send;
  expectOnly(check(b), Rule::Instance);
}

TEST_F(ValidatorTest, OutOfRangeIdsAreReferences) {
  SolutionBuilder b(problem_);
  b.solution().nodes.push_back({99, 0, Role::None, kNoId});
  b.solution().connect(NodeRef::instance(0), NodeRef::goal(42), b.type("f1"));
  const auto r = check(b);
  expectOnly(r, Rule::Reference);
}

TEST_F(ValidatorTest, ReportsEveryBrokenRuleNotOnlyTheFirst) {
  SolutionBuilder b(problem_);
  const auto h = helpR1(b);
  b.solution().nodes[h.p3].about = *problem_.team.findRobot("r1");  // about
  const auto x = b.node("r2", "cs_own", "send");                    // idle, and unfed
  (void)x;
  const auto p1 = b.node("r1", "ps1_gps");  // sensor (and idle)
  (void)p1;
  const auto r = check(b);
  for (Rule rule : {Rule::About, Rule::Idle, Rule::Feed, Rule::Sensor}) EXPECT_TRUE(r.has(rule)) << dump(r);
}

}  // namespace
}  // namespace sbcorla
