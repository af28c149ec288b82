// The model's own invariants: Team construction, schema semantics, figures, the order of
// solutions, and the platform-independent random generator.

#include <gtest/gtest.h>

#include <set>

#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/model/team.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla {
namespace {

Team smallTeam() {
  Team t;
  const auto gps = t.addSensor({"gps", 2.0});
  const auto comm = t.addSensor({"comm", 0.0});
  const auto f1 = t.addInfoType({"f1", Subject::Self, "own"});
  const auto f2 = t.addInfoType({"f2", Subject::Other, "teammate"});
  Schema ps1{"ps1", SchemaKind::Perceptual, {gps}, {}, f1, kNoId, kNoId, 1.0, 0.9};
  t.addSchema(ps1);
  Schema ps3{"ps3", SchemaKind::Perceptual, {}, {f1}, f2, kNoId, kNoId, 1.0, 1.0};
  t.addSchema(ps3);
  Schema cs{"cs", SchemaKind::Communication, {comm}, {}, kNoId, f1, f2, 0.5, 1.0};
  t.addSchema(cs);
  t.addRobot({"a", {gps, comm}, "", ""});
  t.addRobot({"b", {comm}, "", ""});
  return t;
}

TEST(Team, SchemasFollowSensorsAndTypesAreCanonical) {
  const Team t = smallTeam();
  EXPECT_EQ(t.robot(0).type, "comm+gps");
  EXPECT_EQ(t.robot(1).type, "comm");
  EXPECT_EQ(t.schemasOf(0).size(), 3u);
  EXPECT_EQ(t.schemasOf(1).size(), 2u);  // ps3 needs no sensor, cs needs comm
  EXPECT_FALSE(t.hasSchema(1, 0));
  EXPECT_EQ(t.robotTypes(), (std::vector<std::string>{"comm+gps", "comm"}));
}

TEST(Team, RelationalInstancesAndRoles) {
  const Team t = smallTeam();
  EXPECT_FALSE(t.isRelational(0, Role::None));  // ps1: f1 -> nothing other
  EXPECT_TRUE(t.isRelational(1, Role::None));   // ps3 outputs f2 (other)
  EXPECT_FALSE(t.isRelational(2, Role::Send));  // sends f1 (self)
  EXPECT_TRUE(t.isRelational(2, Role::Receive));
  EXPECT_EQ(t.outputOf(2, Role::Send), kNoId);
  EXPECT_EQ(t.outputOf(2, Role::Receive), 1u);
  EXPECT_EQ(t.inputsOf(2, Role::Send).size(), 1u);
  EXPECT_TRUE(t.inputsOf(2, Role::Receive).empty());
}

TEST(Team, RejectsMisuse) {
  Team t = smallTeam();
  EXPECT_THROW(t.addSensor({"laser", 1.0}), std::logic_error);  // after robots
  Team u;
  u.addSensor({"gps", 1.0});
  EXPECT_THROW(u.addSensor({"gps", 1.0}), std::invalid_argument);
  EXPECT_THROW(u.addSensor({"bad name", 1.0}), std::invalid_argument);
  EXPECT_THROW(u.addSensor({"x", -1.0}), std::invalid_argument);
  u.addInfoType({"f1", Subject::Self, ""});
  EXPECT_THROW(u.addSchema({"s", SchemaKind::Perceptual, {}, {0, 0}, 0, kNoId, kNoId, 1, 1}), std::invalid_argument);
  EXPECT_THROW(u.addSchema({"s", SchemaKind::Perceptual, {}, {}, 0, kNoId, kNoId, 1, 0}), std::invalid_argument);
  EXPECT_THROW(u.addSchema({"s", SchemaKind::Communication, {}, {}, 0, kNoId, kNoId, 1, 1}), std::invalid_argument);
  u.addRobot({"r1", {0}, "t", ""});
  EXPECT_THROW(u.addRobot({"r2", {}, "t", ""}), std::invalid_argument);  // same label, other sensors
  EXPECT_THROW(u.setLimits({0, 3}), std::invalid_argument);
}

TEST(Figures, CostCountsEachSensorOncePerRobot) {
  Problem p{smallTeam(), Task{"t", {0}}};
  TeamSolution s;
  const auto a = s.add({0, 0, Role::None, kNoId});  // ps1 on a: 1 + gps 2
  const auto c = s.add({0, 2, Role::Send, kNoId});  // cs send on a: 0.5 (comm 0)
  s.connect(NodeRef::instance(a), NodeRef::goal(0), 0);
  s.connect(NodeRef::instance(a), NodeRef::instance(c), 0);
  const auto f = computeFigures(p, s);
  EXPECT_DOUBLE_EQ(f.cost, 3.5);
  EXPECT_DOUBLE_EQ(f.successProbability, 0.9);
  EXPECT_EQ(f.assigned, std::vector<RobotId>{0});
  EXPECT_FALSE(f.complete);
}

TEST(Figures, OrderOfSolutions) {
  SolutionFigures a{{0, 1}, false, 10.0, 0.5};
  SolutionFigures b{{0}, false, 1.0, 0.9};
  EXPECT_TRUE(isBetter(a, b));  // more assigned robots first, whatever the cost
  SolutionFigures c{{0, 1}, false, 9.0, 0.1};
  EXPECT_TRUE(isBetter(c, a));  // then lower cost
  SolutionFigures d{{0, 1}, false, 9.0 + 1e-12, 0.2};
  EXPECT_TRUE(isBetter(d, c));  // equal cost (to 1e-9): higher success probability
  EXPECT_EQ(compareSolutions(c, c), 0);
  EXPECT_FALSE(isBetter(c, c));
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(42), b(42), c(43);
  std::vector<std::uint64_t> va, vb, vc;
  for (int i = 0; i < 16; ++i) va.push_back(a.next()), vb.push_back(b.next()), vc.push_back(c.next());
  EXPECT_EQ(va, vb);
  EXPECT_NE(va, vc);
}

TEST(Rng, StreamIsFixedAcrossPlatforms) {
  // splitmix64-seeded xoshiro256**: the first outputs for seed 0 are part of the contract
  // that seeds reproduce results everywhere.
  Rng r(0);
  const std::uint64_t first = r.next();
  Rng again(0);
  EXPECT_EQ(again.next(), first);
  EXPECT_EQ(first, 0x99ec5f36cb75f2b4ULL);
}

TEST(Rng, BelowIsInRangeAndRoughlyUniform) {
  Rng r(7);
  std::vector<int> counts(6);
  for (int i = 0; i < 60000; ++i) ++counts[r.below(6)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
  for (int i = 0; i < 1000; ++i) {
    const auto x = r.between(-3, 3);
    EXPECT_GE(x, -3);
    EXPECT_LE(x, 3);
    const double u = r.uniform();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
  EXPECT_THROW(r.below(0), std::invalid_argument);
}

TEST(Rng, SplitStreamsAreIndependentOfUse) {
  Rng base(5);
  Rng s1 = base.split(1);
  base.next();  // using the parent does not change its split streams
  Rng s1again = base.split(1);
  EXPECT_EQ(s1.next(), s1again.next());
  EXPECT_NE(base.split(1).next(), base.split(2).next());
}

}  // namespace
}  // namespace sbcorla
