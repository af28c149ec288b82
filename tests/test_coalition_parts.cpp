// Which parts of a coalition are harvested (src/chunks/coalition_parts.hpp): one subset per
// set of alike connected subsets must give exactly the templates that building every subset
// and leaving out those that fall apart gives.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <map>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "coalition_parts.hpp"
#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "support/random_problem.hpp"

namespace sbcorla {
namespace {

using detail::PartSearch;

/// Both enumerations agree template by template; returns how many templates there are.
std::size_t expectSameTemplates(const Problem& p, const TeamSolution& s, const std::string& what) {
  const auto fast = detail::harvestCoalitions(p, s, PartSearch::OnePerShape);
  const auto every = detail::harvestCoalitions(p, s, PartSearch::EverySubset);
  EXPECT_EQ(fast.size(), every.size()) << what;
  for (std::size_t i = 0; i < std::min(fast.size(), every.size()); ++i) {
    EXPECT_EQ(fast[i].key(), every[i].key()) << what << ", template " << i;
    EXPECT_DOUBLE_EQ(fast[i].cost(), every[i].cost()) << what << ", template " << i;
    EXPECT_EQ(coalitionDefect(fast[i]), std::nullopt) << what << ", template " << i;  // import and ECA3 take it
  }
  return fast.size();
}

/// The largest coalition of a solution: its served robots and the parts' classes.
struct LargestCoalition {
  std::size_t served = 0, classes = 0;
};

LargestCoalition largestCoalition(const Problem& p, const TeamSolution& s) {
  detail::FeedLists feeders(s.nodes.size()), goalsOf(p.team.robotCount());
  for (const SolutionEdge& e : s.edges)
    (e.to.isGoal() ? goalsOf : feeders)[e.to.index].push_back({e.from.index, e.info});
  // Robots joined by an instance's partner, a link or a goal edge (every node of these plans
  // feeds a goal), as harvestCoalitions joins them.
  std::vector<RobotId> root(p.team.robotCount());
  std::iota(root.begin(), root.end(), RobotId{0});
  const auto find = [&](RobotId x) {
    while (root[x] != x) x = root[x];
    return x;
  };
  const auto unite = [&](RobotId a, RobotId b) { root[find(a)] = find(b); };
  for (const SchemaInstance& n : s.nodes)
    if (n.about != kNoId) unite(n.robot, n.about);
  for (const SolutionEdge& e : s.edges)
    unite(s.nodes[e.from.index].robot, e.to.isGoal() ? RobotId(e.to.index) : s.nodes[e.to.index].robot);
  std::map<RobotId, std::vector<RobotId>> served;
  for (RobotId r = 0; r < p.team.robotCount(); ++r)
    if (!goalsOf[r].empty()) served[find(r)].push_back(r);
  LargestCoalition largest;
  for (auto& [r, members] : served) {
    if (members.size() <= largest.served) continue;
    const std::size_t count = members.size();
    const detail::CoalitionParts parts(p, s, feeders, goalsOf, std::move(members));
    largest = {count, parts.classCount()};
  }
  return largest;
}

SolveResult ca(const Problem& p, std::uint64_t trials) {
  CaParams params;
  params.trials = trials;
  return CaSolver(params).solve(p, Termination{});
}

TEST(CoalitionParts, OnePerShapeGivesWhatEverySubsetGivesOnTheApplications) {
  for (Application app : {Application::A, Application::B, Application::C, Application::D})
    for (int robots : {8, 20, 40})
      for (std::uint64_t seed : {1, 2}) {
        const Problem p = generateApplication(app, robots, seed);
        const SolveResult r = ca(p, 3);
        ASSERT_TRUE(validate(p, r.solution).valid());
        expectSameTemplates(p, r.solution,
                            fmt::format("app {} robots {} seed {}", static_cast<int>(app), robots, seed));
      }
}

TEST(CoalitionParts, OnePerShapeGivesWhatEverySubsetGivesOnRandomSolutions) {
  // Random teams of 7-14 robots and random valid plans that share instances: coalitions of
  // more than six served robots, helpers that are served too, partners on other robots.
  std::size_t large = 0, withTwins = 0;
  for (std::uint64_t stream = 0; stream < 60; ++stream) {
    Rng rng(1000 + stream);
    test::RandomProblemOptions options;
    options.minRobots = 7;
    options.maxRobots = 14;
    const Problem p = test::randomProblem(rng, options);
    const TeamSolution s = test::randomValidSolution(p, rng, 4);
    ASSERT_TRUE(validate(p, s).valid());
    expectSameTemplates(p, s, fmt::format("stream {}", stream));
  }
  // The applications' plans have large coalitions of twins (B: robots that share a helper's
  // instances); make sure the class path ran on one.
  for (std::uint64_t seed : {1, 2}) {
    const Problem p = generateApplication(Application::B, 12, seed);
    const auto c = largestCoalition(p, ca(p, 3).solution);
    if (c.served > detail::CoalitionParts::kAllPartsUpTo) ++large;
    if (c.served > detail::CoalitionParts::kAllPartsUpTo && c.classes < c.served) ++withTwins;
  }
  EXPECT_GT(large, 0u);
  EXPECT_GT(withTwins, 0u);
}

/// The robot lines of eight followers f1-f8 that have only a radio.
std::string eightFollowers() {
  std::string lines;
  for (int i = 1; i <= 8; ++i) lines += fmt::format("    - {{id: f{}, sensors: [comm], type: follower}}\n", i);
  return lines;
}

/// Two watchers that see each other and four followers each: a follower's plan is only
/// instances about it (its watcher's camera and send, its receive), so followers of one
/// watcher are twins and followers of different watchers differ only by that watcher.
Problem watchers() {
  auto parsed = parseTeamText(R"(team:
  sensors: {gps: {cost: 2}, camera: {cost: 1}, comm: {}}
  info_types:
    pos: {about: self}
    seen: {about: other}
  schemas:
    - {name: ps_gps, kind: perceptual, sensors: [gps], inputs: [], output: pos, cost: 1}
    - {name: ps_cam, kind: perceptual, sensors: [camera], inputs: [], output: seen, cost: 1}
    - {name: cs_seen, kind: communication, sensors: [comm], send: seen, receive: pos, cost: 0.5}
  robots:
    - {id: w1, sensors: [gps, camera, comm], type: leader}
    - {id: w2, sensors: [camera, comm], type: watcher}
)" + eightFollowers() + R"(  limits: {max_subteam: 3, max_help: 5}
task: {requires: [pos]}
)",
                              "watchers.yaml");
  return Problem{std::move(parsed.team), *parsed.task};
}

TEST(CoalitionParts, FollowersOfDifferentWatchersAreNotTwins) {
  const Problem p = watchers();
  const SolveResult r = ca(p, 20);
  ASSERT_TRUE(r.figures.complete);
  // Watchers w1 and w2 (each served by the other), followers of w1, followers of w2.
  const auto c = largestCoalition(p, r.solution);
  EXPECT_EQ(c.served, 10u);
  std::size_t watched[2] = {0, 0};
  for (const SchemaInstance& n : r.solution.nodes)
    if (n.about != kNoId && p.team.robot(n.about).type == "follower") ++watched[n.robot];
  ASSERT_GT(watched[0], 1u);
  ASSERT_GT(watched[1], 1u);
  EXPECT_EQ(c.classes, 4u);
  // Two followers of one watcher make a part of three robots, one per watcher type; two of
  // different watchers share no robot, so they make none.
  const auto templates = harvestCoalitions(p, r.solution);
  std::multiset<std::size_t> followerPairs;
  for (const auto& t : templates) {
    const bool followersOnly = std::all_of(t.goals.begin(), t.goals.end(), [&](const CoalitionGoal& g) {
      return t.graph.robotTypes[g.robot] == "follower";
    });
    if (t.servedCount() == 2 && followersOnly) followerPairs.insert(t.robotCount());
  }
  EXPECT_EQ(followerPairs, (std::multiset<std::size_t>{3, 3}));
  expectSameTemplates(p, r.solution, "watchers");
}

TEST(CoalitionParts, FollowersSeenFromDifferentFixesAreNotTwins) {
  // One watcher with two fixes of its own position (GPS and laser) and eight followers; it
  // sees the odd ones from its GPS fix and the even ones from its laser fix (a plan no
  // solver would choose, but a valid one). Followers differ only by the fix their watcher's
  // instances about them use.
  auto parsed = parseTeamText(R"(team:
  sensors: {gps: {cost: 2}, laser: {cost: 2}, camera: {cost: 1}, comm: {}}
  info_types:
    pos: {about: self}
    seen: {about: other}
  schemas:
    - {name: ps_gps, kind: perceptual, sensors: [gps], inputs: [], output: pos, cost: 1}
    - {name: ps_laser, kind: perceptual, sensors: [laser], inputs: [], output: pos, cost: 1}
    - {name: ps_see, kind: perceptual, sensors: [camera], inputs: [pos], output: seen, cost: 1}
    - {name: cs_seen, kind: communication, sensors: [comm], send: seen, receive: pos, cost: 0.5}
  robots:
    - {id: w, sensors: [gps, laser, camera, comm], type: watcher}
)" + eightFollowers() + R"(  limits: {max_subteam: 2, max_help: 8}
task: {requires: [pos]}
)",
                              "one_watcher.yaml");
  const Problem p{std::move(parsed.team), *parsed.task};
  const Team& team = p.team;
  const auto schema = [&](const char* name) { return *team.findSchema(name); };
  const TypeId pos = *team.findInfoType("pos"), seen = *team.findInfoType("seen");
  TeamSolution s;
  const std::uint32_t fix[2] = {s.add({0, schema("ps_gps"), Role::None, kNoId}),
                                s.add({0, schema("ps_laser"), Role::None, kNoId})};
  s.connect(NodeRef::instance(fix[0]), NodeRef::goal(0), pos);
  for (RobotId f = 1; f <= 8; ++f) {
    const auto see = s.add({0, schema("ps_see"), Role::None, f});
    const auto send = s.add({0, schema("cs_seen"), Role::Send, f});
    const auto receive = s.add({f, schema("cs_seen"), Role::Receive, kNoId});
    s.connect(NodeRef::instance(fix[f % 2 == 0 ? 1 : 0]), NodeRef::instance(see), pos);
    s.connect(NodeRef::instance(see), NodeRef::instance(send), seen);
    s.connect(NodeRef::instance(send), NodeRef::instance(receive), seen);
    s.connect(NodeRef::instance(receive), NodeRef::goal(f), pos);
  }
  ASSERT_TRUE(validate(p, s).valid()) << validate(p, s).violations.front().message;
  const auto c = largestCoalition(p, s);
  EXPECT_EQ(c.served, 9u);
  EXPECT_EQ(c.classes, 3u);  // the watcher, followers seen from GPS, from laser
  // Pairs of followers: both seen from GPS, both from laser, one of each.
  std::size_t followerPairs = 0;
  for (const auto& t : harvestCoalitions(p, s))
    if (t.servedCount() == 2 && t.robotCount() == 3) ++followerPairs;
  EXPECT_EQ(followerPairs, 3u);
  expectSameTemplates(p, s, "one watcher");
}

TEST(CoalitionParts, AChainGivesItsRunsOfUpToThreeRobotsAndTheWhole) {
  // Application C is a chain: robot i follows robot i - 1, whose position it needs, and every
  // robot has its own type. A part is connected only when its robots are consecutive, so a
  // team of n gives its n robots, n - 1 pairs, n - 2 triples and the whole: 3n - 2
  // templates, where every subset of up to three would give n + n(n-1)/2 + n(n-1)(n-2)/6 + 1.
  for (int n : {10, 30}) {
    const Problem p = generateApplication(Application::C, n, 1);
    const SolveResult r = ca(p, 1);
    ASSERT_TRUE(r.figures.complete);
    const auto templates = harvestCoalitions(p, r.solution);
    EXPECT_EQ(templates.size(), static_cast<std::size_t>(3 * n - 2)) << n << " robots";
    EXPECT_EQ(templates.front().servedCount(), static_cast<std::size_t>(n));
    for (std::size_t i = 1; i < templates.size(); ++i) EXPECT_LE(templates[i].servedCount(), 3u);
  }
}

}  // namespace
}  // namespace sbcorla
