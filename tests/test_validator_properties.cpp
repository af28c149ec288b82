// Property tests: random solutions grown under every rule always validate, and each single
// random corruption of one is caught (with the rule it breaks, where that is determined).

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "sbcorla/model/validator.hpp"
#include "support/random_problem.hpp"

namespace sbcorla {
namespace {

std::string dump(const Problem& p, const TeamSolution& s, const ValidationReport& r) {
  std::string out;
  for (const auto& v : r.violations) out += "[" + std::string(ruleName(v.rule)) + "] " + v.message + "\n";
  for (std::uint32_t i = 0; i < s.nodes.size(); ++i) out += "  " + s.describe(p.team, i) + "\n";
  for (const auto& e : s.edges)
    out += "  " + s.name(p.team, e.from) + " -> " + s.name(p.team, e.to) + " " + p.team.infoType(e.info).name + "\n";
  return out;
}

enum class Corruption {
  DropEdge,
  DoubleEdge,
  DoubleGoalEdge,
  Retype,
  GoalToOtherRobot,
  AboutOnPlain,
  DropAbout,
  AboutSelf,
  CopyNode,
  IdleProducer,
  ChangePartner
};

struct Outcome {
  bool applied = false;
  std::optional<Rule> expect;  // the rule it must break, when determined
};

Outcome corrupt(const Problem& p, TeamSolution& s, Corruption c, Rng& rng) {
  const Team& team = p.team;
  auto pickEdge = [&](auto pred) -> std::optional<std::size_t> {
    std::vector<std::size_t> ok;
    for (std::size_t i = 0; i < s.edges.size(); ++i)
      if (pred(s.edges[i])) ok.push_back(i);
    if (ok.empty()) return std::nullopt;
    return ok[rng.below(ok.size())];
  };
  auto pickNode = [&](auto pred) -> std::optional<std::uint32_t> {
    std::vector<std::uint32_t> ok;
    for (std::uint32_t i = 0; i < s.nodes.size(); ++i)
      if (pred(i)) ok.push_back(i);
    if (ok.empty()) return std::nullopt;
    return ok[rng.below(ok.size())];
  };
  auto relational = [&](std::uint32_t i) { return team.isRelational(s.nodes[i].schema, s.nodes[i].role); };
  switch (c) {
    case Corruption::DropEdge:
      if (auto e = pickEdge([](const SolutionEdge& x) { return !x.to.isGoal(); })) {
        s.edges.erase(s.edges.begin() + static_cast<std::ptrdiff_t>(*e));
        return {true, Rule::Feed};
      }
      return {};
    case Corruption::DoubleEdge:
      if (auto e = pickEdge([](const SolutionEdge& x) { return !x.to.isGoal(); })) {
        s.edges.push_back(s.edges[*e]);
        return {true, Rule::Feed};
      }
      return {};
    case Corruption::DoubleGoalEdge:
      if (auto e = pickEdge([](const SolutionEdge& x) { return x.to.isGoal(); })) {
        s.edges.push_back(s.edges[*e]);
        return {true, Rule::Goal};
      }
      return {};
    case Corruption::Retype:
      if (!s.edges.empty()) {
        auto& e = s.edges[rng.below(s.edges.size())];
        e.info = static_cast<TypeId>((e.info + 1 + rng.below(team.infoTypes().size() - 1)) % team.infoTypes().size());
        return {true, std::nullopt};
      }
      return {};
    case Corruption::GoalToOtherRobot:
      if (auto e = pickEdge([](const SolutionEdge& x) { return x.to.isGoal(); })) {
        auto& edge = s.edges[*e];
        edge.to.index =
            static_cast<RobotId>((edge.to.index + 1 + rng.below(team.robotCount() - 1)) % team.robotCount());
        return {true, Rule::Goal};
      }
      return {};
    case Corruption::AboutOnPlain:
      if (auto n = pickNode([&](std::uint32_t i) { return !relational(i); })) {
        s.nodes[*n].about = static_cast<RobotId>((s.nodes[*n].robot + 1) % team.robotCount());
        return {true, Rule::About};
      }
      return {};
    case Corruption::DropAbout:
      if (auto n = pickNode(relational)) {
        s.nodes[*n].about = kNoId;
        return {true, Rule::About};
      }
      return {};
    case Corruption::AboutSelf:
      if (auto n = pickNode(relational)) {
        s.nodes[*n].about = s.nodes[*n].robot;
        return {true, Rule::About};
      }
      return {};
    case Corruption::CopyNode:
      if (!s.nodes.empty()) {
        s.add(s.nodes[rng.below(s.nodes.size())]);
        return {true, Rule::Instance};
      }
      return {};
    case Corruption::IdleProducer: {
      // A fresh instance of an input-less, non-relational schema that feeds nothing.
      std::vector<SchemaInstance> fresh;
      for (RobotId r = 0; r < team.robotCount(); ++r)
        for (SchemaId sc : team.schemasOf(r)) {
          const Schema& schema = team.schema(sc);
          SchemaInstance n{r, sc, Role::None, kNoId};
          if (!schema.isCommunication() && schema.inputs.empty() && !team.isRelational(sc, Role::None) &&
              std::find(s.nodes.begin(), s.nodes.end(), n) == s.nodes.end())
            fresh.push_back(n);
        }
      if (fresh.empty()) return {};
      s.add(fresh[rng.below(fresh.size())]);
      return {true, Rule::Idle};
    }
    case Corruption::ChangePartner: {
      // A relational node whose partner an `other` input or a consumer depends on (a goal
      // takes an `other` type about any teammate, so a partner change there is legal).
      auto n = pickNode([&](std::uint32_t i) {
        if (!relational(i) || team.robotCount() < 3) return false;
        for (const auto& e : s.edges)
          if (team.isOther(e.info) &&
              ((e.from == NodeRef::instance(i) && !e.to.isGoal()) || e.to == NodeRef::instance(i)))
            return true;
        return false;
      });
      if (!n) return {};
      auto& node = s.nodes[*n];
      RobotId next = node.about;
      do next = static_cast<RobotId>(rng.below(team.robotCount()));
      while (next == node.about || next == node.robot);
      node.about = next;
      return {true, std::nullopt};
    }
  }
  return {};
}

TEST(ValidatorProperties, RandomSolutionsValidateAndEveryCorruptionIsCaught) {
  constexpr int kSeeds = 3000;
  int served = 0, withLinks = 0, withRelational = 0;
  std::map<Corruption, int> applied;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    Rng rng(static_cast<std::uint64_t>(seed));
    const Problem p = test::randomProblem(rng);
    const TeamSolution s = test::randomValidSolution(p, rng);
    const auto report = validate(p, s);
    ASSERT_TRUE(report.valid()) << "seed " << seed << "\n" << dump(p, s, report);
    served += !report.figures.assigned.empty();
    bool link = false, rel = false;
    for (const auto& n : s.nodes) {
      link = link || n.role == Role::Receive;
      rel = rel || n.about != kNoId;
    }
    withLinks += link;
    withRelational += rel;
    for (int c = 0; c <= static_cast<int>(Corruption::ChangePartner); ++c) {
      TeamSolution bad = s;
      const auto kind = static_cast<Corruption>(c);
      const Outcome o = corrupt(p, bad, kind, rng);
      if (!o.applied) continue;
      ++applied[kind];
      const auto r = validate(p, bad);
      ASSERT_FALSE(r.valid()) << "seed " << seed << " corruption " << c << " not caught\n" << dump(p, bad, r);
      if (o.expect) {
        EXPECT_TRUE(r.has(*o.expect)) << "seed " << seed << " corruption " << c << "\n" << dump(p, bad, r);
      }
    }
  }
  // The generator must exercise what it claims to: served robots, links and partners.
  EXPECT_GT(served, kSeeds / 2);
  EXPECT_GT(withLinks, kSeeds / 10);
  EXPECT_GT(withRelational, kSeeds / 5);
  for (int c = 0; c <= static_cast<int>(Corruption::ChangePartner); ++c)
    EXPECT_GT(applied[static_cast<Corruption>(c)], kSeeds / 20) << "corruption " << c << " rarely applicable";
  std::printf("served %d, with links %d, with partners %d of %d random solutions\n", served, withLinks, withRelational,
              kSeeds);
}

TEST(ValidatorProperties, FiguresMatchAnIndependentRecount) {
  for (int seed = 1; seed <= 100; ++seed) {
    Rng rng(static_cast<std::uint64_t>(seed) * 7919);
    const Problem p = test::randomProblem(rng);
    const TeamSolution s = test::randomValidSolution(p, rng);
    const auto f = computeFigures(p, s);
    // Recount: node costs, then each (robot, sensor) once; goal edges per robot.
    double cost = 0, success = 1;
    std::set<std::pair<RobotId, SensorId>> sensors;
    for (const auto& n : s.nodes) {
      cost += p.team.schema(n.schema).cost;
      success *= p.team.schema(n.schema).success;
      for (SensorId x : p.team.schema(n.schema).sensors) sensors.insert({n.robot, x});
    }
    for (const auto& [r, x] : sensors) cost += p.team.sensor(x).cost;
    std::map<RobotId, std::set<TypeId>> got;
    for (const auto& e : s.edges)
      if (e.to.isGoal()) got[e.to.index].insert(e.info);
    std::vector<RobotId> assigned;
    for (const auto& [r, types] : got)
      if (types.size() == p.task.required.size()) assigned.push_back(r);
    EXPECT_NEAR(f.cost, cost, 1e-9);
    EXPECT_NEAR(f.successProbability, success, 1e-12);
    EXPECT_EQ(f.assigned, assigned);
  }
}

}  // namespace
}  // namespace sbcorla
