// EL's building blocks on hand-built graphs: the genome space, Figure 4.1's crossover,
// mutation, delete_alternate_ways, fitness, selection and pruning.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/evolve/fitness.hpp"
#include "sbcorla/evolve/genome.hpp"
#include "sbcorla/evolve/genome_space.hpp"
#include "sbcorla/evolve/pruning.hpp"
#include "sbcorla/evolve/selection.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/model/validator.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"
#include "support/random_problem.hpp"

namespace sbcorla {
namespace {

using test::dissertation;
using test::dump;

/// The connection (robot a, schema a, role a) -> (robot b, schema b, role b), or a goal.
std::uint32_t conn(const GenomeSpace& space, const char* ra, const char* sa, Role roleA, const char* rb, const char* sb,
                   Role roleB = Role::None) {
  const Team& t = space.problem().team;
  const auto from = space.find(*t.findRobot(ra), *t.findSchema(sa), roleA);
  const auto to =
      sb == nullptr ? space.goalNode(*t.findRobot(rb)) : space.find(*t.findRobot(rb), *t.findSchema(sb), roleB);
  EXPECT_NE(from, kNoId) << ra << " " << sa;
  EXPECT_NE(to, kNoId) << rb << " " << (sb ? sb : "goal");
  const auto c = space.findConnection(from, to);
  EXPECT_NE(c, kNoId) << ra << ":" << sa << " -> " << rb << ":" << (sb ? sb : "goal");
  return c;
}
std::uint32_t conn(const GenomeSpace& space, const char* ra, const char* sa, const char* rb, const char* sb) {
  return conn(space, ra, sa, Role::None, rb, sb, Role::None);
}

TEST(GenomeSpace, DissertationExampleCountsByHand) {
  const Problem p = dissertation();
  const GenomeSpace space(p);
  // r1, r2 (comm): ps2 ps3 ps4 ms + two nodes per cs_own, cs_other = 8; r3, r4 add
  // ps1_gps = 9; r5 adds ps1_laser and ps5 = 10.
  EXPECT_EQ(space.schemaNodeCount(), 8u + 8 + 9 + 9 + 10);
  EXPECT_EQ(space.nodeCount(), space.schemaNodeCount() + 5);
  EXPECT_EQ(schemaNodeCount(p), 44u);
  // Links: every ordered pair of the 5 robots, for each of the 2 communication schemas.
  EXPECT_EQ(space.linkCount(), 2u * 5 * 4);
  // r1's local and goal connections, listed by hand: ps2->ms; ps3->ps4, ps3->cs_other.send;
  // ps4->ps3, ps4->ms, ps4->cs_own.send; cs_own.recv->ps4, ->cs_other.send;
  // cs_other.recv->ps3, ->ms, ->cs_own.send; cs_other.recv->goal (the task is f1); ps4->goal.
  std::size_t r1 = 0;
  for (const Connection& c : space.connections())
    if (c.kind != ConnectionKind::Link && space.node(c.from).robot == 0) ++r1;
  EXPECT_EQ(r1, 13u);
  for (const Connection& c : space.connections()) {
    const auto in = space.inputsOf(c.to);
    EXPECT_NE(std::find(in.begin(), in.end(), c.type), in.end());
    if (c.kind == ConnectionKind::Link) {
      EXPECT_EQ(space.node(c.from).role, Role::Send);
      EXPECT_EQ(space.node(c.to).role, Role::Receive);
      EXPECT_NE(space.node(c.from).robot, space.node(c.to).robot);
    } else {
      EXPECT_EQ(space.node(c.from).robot, space.node(c.to).robot);
    }
  }
}

TEST(GenomeSpace, NodesGrowLinearlyAndLinksQuadratically) {
  const Problem p25 = generateApplication(Application::A, 25, 1);
  const Problem p100 = generateApplication(Application::A, 100, 1);
  const GenomeSpace s25(p25), s100(p100);
  // Schema nodes: the schemas of the team plus one extra node per communication schema.
  std::size_t schemas = 0;
  for (RobotId r = 0; r < p100.team.robotCount(); ++r) schemas += p100.team.schemasOf(r).size();
  EXPECT_EQ(s100.schemaNodeCount(), schemas + 2 * 100);  // 2 communication schemas per robot
  EXPECT_EQ(s100.linkCount(), 2u * 100 * 99);
  EXPECT_EQ(s25.linkCount(), 2u * 25 * 24);
}

// Figure 4.1: seven schemas on one robot; S1->S5 is the crossover point.
Problem figure41() {
  const std::string team = R"(
name: figure-4-1
info_types: {a: {about: self}, b: {about: self}, c: {about: self}, d: {about: self}, e: {about: self}}
schemas:
  - {name: S1, kind: perceptual, inputs: [], output: a, cost: 1}
  - {name: S3, kind: perceptual, inputs: [c], output: d, cost: 1}
  - {name: S4, kind: perceptual, inputs: [d], output: e, cost: 1}
  - {name: S5, kind: perceptual, inputs: [a], output: b, cost: 1}
  - {name: S6, kind: perceptual, inputs: [b], output: c, cost: 1}
  - {name: S7, kind: perceptual, inputs: [c], output: e, cost: 1}
robots:
  - {id: r1, sensors: []}
)";
  auto parsed = parseTeamText(team, "figure41.yaml");
  Problem p{std::move(parsed.team), {}};
  p.task = parseTaskText("name: t\nrequires: [e]\n", "task.yaml", p.team);
  return p;
}

TEST(Crossover, ReproducesFigure41) {
  const Problem p = figure41();
  const GenomeSpace space(p);
  const auto s1s5 = conn(space, "r1", "S1", "r1", "S5"), s5s6 = conn(space, "r1", "S5", "r1", "S6"),
             s6s7 = conn(space, "r1", "S6", "r1", "S7"), s6s3 = conn(space, "r1", "S6", "r1", "S3"),
             s3s4 = conn(space, "r1", "S3", "r1", "S4");
  Genome first(space.connectionCount()), second(space.connectionCount());
  for (auto c : {s1s5, s5s6, s6s7}) first.set(c);   // Solution 1 (solid arrows)
  for (auto c : {s1s5, s6s3, s3s4}) second.set(c);  // Solution 2 (dashed arrows)
  const auto [child1, child2] = crossover(space, first, second, s1s5);
  // Solution 1' gets S1->S5 and S6->S3 from Solution 2; Solution 2' gets S5->S6 and
  // S6->S7; S3->S4 is upstream-only and stays in Solution 2'.
  EXPECT_EQ(child1.ids(), (std::vector<std::uint32_t>{std::min(s1s5, s6s3), std::max(s1s5, s6s3)}));
  std::vector<std::uint32_t> expected2{s1s5, s5s6, s6s7, s3s4};
  std::sort(expected2.begin(), expected2.end());
  EXPECT_EQ(child2.ids(), expected2);
  // Crossover only exchanges: every connection stays in exactly as many children as parents.
  for (std::uint32_t c = 0; c < space.connectionCount(); ++c)
    EXPECT_EQ(int(child1.has(c)) + int(child2.has(c)), int(first.has(c)) + int(second.has(c)));
}

TEST(Crossover, RandomPointConservesConnections) {
  const Problem p = generateApplication(Application::B, 6, 3);
  const GenomeSpace space(p);
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    Rng rng(seed);
    const Genome a = randomGenome(space, 0.5, 0.3, rng), b = randomGenome(space, 0.5, 0.3, rng);
    const auto [x, y] = crossover(space, a, b, rng);
    for (std::uint32_t c = 0; c < space.connectionCount(); ++c)
      ASSERT_EQ(int(x.has(c)) + int(y.has(c)), int(a.has(c)) + int(b.has(c)));
  }
}

TEST(Crossover, ExchangesThePointAndEverythingDownstreamOfItOnA_D) {
  // Reference: Figure 4.1's rule connection by connection (the operator works by words).
  const auto reference = [](const GenomeSpace& space, const Genome& first, const Genome& second, std::uint32_t point) {
    Genome a = first, b = second;
    const auto swap = [&](std::uint32_t c) {
      a.assign(c, second.has(c));
      b.assign(c, first.has(c));
    };
    swap(point);
    std::vector<char> seen(space.nodeCount(), 0);
    std::vector<std::uint32_t> stack{space.connection(point).to};
    seen[stack.back()] = 1;
    while (!stack.empty()) {
      const std::uint32_t node = stack.back();
      stack.pop_back();
      for (std::uint32_t c : space.outgoing(node)) {
        swap(c);
        if (first.has(c) && !seen[space.connection(c).to]) {
          seen[space.connection(c).to] = 1;
          stack.push_back(space.connection(c).to);
        }
      }
    }
    return std::pair{a, b};
  };
  std::size_t changed = 0;
  for (Application app : {Application::A, Application::B, Application::C, Application::D}) {
    const Problem p = generateApplication(app, 9, 2);
    const GenomeSpace space(p);
    Rng rng(7);
    for (int trial = 0; trial < 40; ++trial) {
      const double rate = trial % 2 == 0 ? 0.3 : 0.8;
      const Genome x = randomGenome(space, rate, rate, rng), y = randomGenome(space, rate, rate, rng);
      const auto point = static_cast<std::uint32_t>(x.nth(rng.below(x.count())));
      const auto got = crossover(space, x, y, point);
      const auto want = reference(space, x, y, point);
      ASSERT_EQ(got.first, want.first) << "trial " << trial;
      ASSERT_EQ(got.second, want.second) << "trial " << trial;
      if (!(got.first == x)) ++changed;
    }
  }
  EXPECT_GT(changed, 100u);
}

TEST(Genome, RangeOperationsMatchBitByBit) {  // forEachIn, bits, assignRange
  Rng rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t size = 1 + rng.below(300);
    Genome g(size), source(size);
    for (std::uint32_t c = 0; c < size; ++c) {
      if (rng.uniform() < 0.5) g.set(c);
      if (rng.uniform() < 0.5) source.set(c);
    }
    auto first = static_cast<std::uint32_t>(rng.below(size + 1));
    auto last = static_cast<std::uint32_t>(rng.below(size + 1));
    if (first > last) std::swap(first, last);
    std::vector<std::uint32_t> seen, want;
    g.forEachIn(first, last, [&](std::uint32_t c) { seen.push_back(c); });
    for (std::uint32_t c = first; c < last; ++c)
      if (g.has(c)) want.push_back(c);
    ASSERT_EQ(seen, want) << "size " << size << " [" << first << ", " << last << ")";
    if (last > first) {
      const unsigned count = std::min(64u, last - first);
      std::uint64_t bits = 0;
      for (unsigned k = 0; k < count; ++k) bits |= std::uint64_t{g.has(first + k)} << k;
      ASSERT_EQ(g.bits(first, count), bits) << "size " << size << " first " << first << " count " << count;
    }
    Genome copy = g;
    copy.assignRange(source, first, last);
    for (std::uint32_t c = 0; c < size; ++c)
      ASSERT_EQ(copy.has(c), c >= first && c < last ? source.has(c) : g.has(c)) << "bit " << c;
  }
}

TEST(Mutation, ChangesExactlyOneConnection) {
  const Problem p = generateApplication(Application::A, 8, 2);
  const GenomeSpace space(p);
  Rng rng(7);
  Genome g = randomGenome(space, 0.5, 0.5, rng);
  std::size_t added = 0, deleted = 0;
  for (int i = 0; i < 200; ++i) {
    const Genome before = g;
    const auto c = mutate(space, g, rng);
    std::size_t differing = 0;
    for (std::uint32_t k = 0; k < space.connectionCount(); ++k) differing += before.has(k) != g.has(k);
    ASSERT_EQ(differing, 1u);
    ASSERT_NE(before.has(c), g.has(c));
    (g.has(c) ? added : deleted) += 1;
  }
  EXPECT_GT(added, 0u);  // both directions happen
  EXPECT_GT(deleted, 0u);
}

TEST(InitialPopulation, ConnectionRatesAreRespected) {
  const Problem p = generateApplication(Application::A, 20, 1);
  const GenomeSpace space(p);
  Rng rng(3);
  const Genome g = randomGenome(space, 0.8, 0.2, rng);
  std::size_t local = 0, links = 0;
  g.forEach([&](std::uint32_t c) { (c < space.linkBegin() ? local : links) += 1; });
  EXPECT_NEAR(double(local) / double(space.linkBegin()), 0.8, 0.05);
  EXPECT_NEAR(double(links) / double(space.linkCount()), 0.2, 0.03);
  const Genome none = randomGenome(space, 0, 0, rng);
  EXPECT_EQ(none.count(), 0u);
  const Genome all = randomGenome(space, 1, 1, rng);
  EXPECT_EQ(all.count(), space.connectionCount());
}

TEST(DeleteAlternateWays, LeavesAtMostOneFeedPerInput) {
  const Problem p = generateApplication(Application::B, 6, 1);
  const GenomeSpace space(p);
  Rng rng(5);
  Genome g = randomGenome(space, 1, 1, rng);
  const Genome before = g;
  const auto deleted = deleteAlternateWays(space, g, rng);
  EXPECT_EQ(before.count() - g.count(), deleted);
  for (std::uint32_t node = 0; node < space.nodeCount(); ++node) {
    std::map<TypeId, int> feeds;
    for (std::uint32_t c : space.incoming(node)) {
      if (g.has(c)) {
        ++feeds[space.connection(c).type];
        EXPECT_TRUE(before.has(c));  // only deletes
      }
    }
    for (const auto& [type, count] : feeds) EXPECT_EQ(count, 1);
    // ... and never empties an input that had feeds.
    std::map<TypeId, int> had;
    for (std::uint32_t c : space.incoming(node))
      if (before.has(c)) ++had[space.connection(c).type];
    EXPECT_EQ(had.size(), feeds.size());
  }
}

TEST(Fitness, HandComputedAndClamped) {
  const ElParams p;  // w_c 0.2, w_x 0.4, w_q 0, w_u 0.4, c_max 30, x_max 200, q_max 50
  // 0.2 (1 - 15/30) + 0.4 (1 - 100/200) + 0 + 0.4 (3/5) = 0.1 + 0.2 + 0.24
  EXPECT_NEAR(fitness(p, {15, 100, 5, 3, 5}).value, 0.54, 1e-12);
  const FitnessValue over = fitness(p, {60, 300, 60, 5, 5});
  EXPECT_NEAR(over.value, 0.4, 1e-12);  // cost and complexity terms clamped to 0
  EXPECT_TRUE(over.costExceeded);
  EXPECT_TRUE(over.complexityExceeded);
  EXPECT_TRUE(over.typesExceeded);
  EXPECT_NEAR(fitness(p, {0, 0, 0, 0, 5}).value, 0.6, 1e-12);  // the empty solution
  ElParams q;
  q.weightTypes = 1;
  EXPECT_NEAR(fitness(q, {0, 0, 25, 0, 5}).value, 0.6 + 0.5, 1e-12);
  EXPECT_FALSE(fitness(q, {30, 200, 50, 5, 5}).costExceeded);  // the maxima themselves are fine
}

TEST(Selection, ProportionateAndTournament) {
  const std::vector<double> f{0.1, 0.3, 0.6, 0.0};
  const Selector roulette(f, true, 0.8);
  Rng rng(11);
  std::vector<int> hits(4, 0);
  const int draws = 20000;
  for (int i = 0; i < draws; ++i) ++hits[roulette.pick(rng)];
  EXPECT_NEAR(hits[0] / double(draws), 0.1, 0.015);
  EXPECT_NEAR(hits[1] / double(draws), 0.3, 0.015);
  EXPECT_NEAR(hits[2] / double(draws), 0.6, 0.015);
  EXPECT_EQ(hits[3], 0);  // fitness 0 is never drawn while others are positive
  // Tournament with rate 1 never returns the less fit of two: index 3 (fitness 0) can
  // only win against itself, i.e. with probability 1/16.
  const Selector always(f, false, 1.0);
  std::fill(hits.begin(), hits.end(), 0);
  for (int i = 0; i < draws; ++i) ++hits[always.pick(rng)];
  EXPECT_NEAR(hits[3] / double(draws), 1.0 / 16, 0.01);
  EXPECT_NEAR(hits[2] / double(draws), 7.0 / 16, 0.015);  // wins every pairing it is in
  // Rate 0: the less fit always wins; the fittest only against itself.
  const Selector never(f, false, 0.0);
  std::fill(hits.begin(), hits.end(), 0);
  for (int i = 0; i < draws; ++i) ++hits[never.pick(rng)];
  EXPECT_NEAR(hits[2] / double(draws), 1.0 / 16, 0.01);
  // All zero: uniform.
  const std::vector<double> zeros(4, 0.0);
  const Selector flat(zeros, true, 0.8);
  std::fill(hits.begin(), hits.end(), 0);
  for (int i = 0; i < draws; ++i) ++hits[flat.pick(rng)];
  for (int h : hits) EXPECT_NEAR(h / double(draws), 0.25, 0.015);
}

TEST(Pruning, KeepsOnlyCompleteFlowsThatReachAGoal) {
  const Problem p = dissertation();
  const GenomeSpace space(p);
  Genome g(space.connectionCount());
  // r3 localises itself by GPS: complete.
  g.set(conn(space, "r3", "ps1_gps", "r3", nullptr));
  // r1: ps4 -> goal, but ps4's inputs are never fed: incomplete.
  g.set(conn(space, "r1", "ps4", "r1", nullptr));
  // r4: ps1_gps -> ms, ps2 -> ms, but ms (f5) reaches no goal (the task is f1).
  g.set(conn(space, "r4", "ps1_gps", "r4", "ms"));
  g.set(conn(space, "r4", "ps2", "r4", "ms"));
  Pruner pruner(space, p.team.limits());
  const PrunedSolution out = pruner.prune(g);
  ASSERT_TRUE(validate(p, out.solution).valid()) << dump(validate(p, out.solution));
  ASSERT_EQ(out.solution.nodes.size(), 1u);
  EXPECT_EQ(out.solution.nodes[0].robot, *p.team.findRobot("r3"));
  EXPECT_EQ(out.solution.edges.size(), 1u);
  EXPECT_EQ(out.figures.assigned, std::vector<RobotId>{*p.team.findRobot("r3")});
  EXPECT_NEAR(out.figures.cost, 1.0 + 2.0, 1e-12);  // ps1_gps + the gps sensor
  EXPECT_EQ(out.fulfilledTypes, 1u);
}

TEST(Pruning, LinksDecidePartnersAsInTheSpecExample) {
  const Problem p = dissertation();
  const GenomeSpace space(p);
  Genome g(space.connectionCount());
  // r5 localises itself, watches r1, computes r1's position and sends it (spec section 4).
  g.set(conn(space, "r5", "ps1_laser", "r5", "ps3"));
  g.set(conn(space, "r5", "ps5", "r5", "ps3"));
  g.set(conn(space, "r5", "ps3", Role::None, "r5", "cs_other", Role::Send));
  g.set(conn(space, "r5", "cs_other", Role::Send, "r1", "cs_other", Role::Receive));
  g.set(conn(space, "r1", "cs_other", Role::Receive, "r1", nullptr));
  g.set(conn(space, "r5", "ps1_laser", "r5", nullptr));
  Pruner pruner(space, p.team.limits());
  const PrunedSolution out = pruner.prune(g);
  const ValidationReport report = validate(p, out.solution);
  ASSERT_TRUE(report.valid()) << dump(report);
  const RobotId r1 = *p.team.findRobot("r1"), r5 = *p.team.findRobot("r5");
  EXPECT_EQ(out.figures.assigned, (std::vector<RobotId>{r1, r5}));
  EXPECT_NEAR(out.figures.cost, 9.5, 1e-9);  // the spec example's cost
  EXPECT_NEAR(out.figures.successProbability, 0.876159, 1e-6);
  for (const SchemaInstance& n : out.solution.nodes)
    if (p.team.isRelational(n.schema, n.role)) {
      EXPECT_EQ(n.about, r1);
    }
  EXPECT_EQ(out.solution.nodes.size(), 5u);
}

TEST(Pruning, NeverLaundersAnotherRobotsPosition) {
  const Problem p = dissertation();
  const GenomeSpace space(p);
  Genome g(space.connectionCount());
  // r5 sends its own position to r1 (f2 about r5 there); r1 forwards it through cs_other
  // to r2, which would take it as its own position: invalid, so r2 is not served.
  g.set(conn(space, "r5", "ps1_laser", Role::None, "r5", "cs_own", Role::Send));
  g.set(conn(space, "r5", "cs_own", Role::Send, "r1", "cs_own", Role::Receive));
  g.set(conn(space, "r1", "cs_own", Role::Receive, "r1", "cs_other", Role::Send));
  g.set(conn(space, "r1", "cs_other", Role::Send, "r2", "cs_other", Role::Receive));
  g.set(conn(space, "r2", "cs_other", Role::Receive, "r2", nullptr));
  Pruner pruner(space, p.team.limits());
  const PrunedSolution out = pruner.prune(g);
  EXPECT_TRUE(validate(p, out.solution).valid());
  EXPECT_TRUE(out.figures.assigned.empty());
  EXPECT_TRUE(out.solution.empty());
}

TEST(Pruning, EnforcesMthAndMss) {
  Problem p = dissertation();
  TeamLimits tight;
  tight.maxHelp = 1;
  tight.maxSubteam = 3;
  p.team.setLimits(tight);
  const GenomeSpace space(p);
  Rng rng(1);
  const Genome all = randomGenome(space, 1, 1, rng);
  Pruner pruner(space, p.team.limits());
  const PrunedSolution out = pruner.prune(all);
  const ValidationReport report = validate(p, out.solution);
  EXPECT_TRUE(report.valid()) << dump(report);
  // Only r5 has the camera that computing r1's or r2's position needs (ps5), and with
  // max_help 1 it can help only one of them: 4 of 5 assigned, never both r1 and r2.
  EXPECT_EQ(out.figures.assigned.size(), 4u);
  p.team.setLimits(TeamLimits{});
  Pruner loose(space, p.team.limits());
  EXPECT_TRUE(loose.prune(all).figures.complete);
  TeamLimits alone;
  alone.maxSubteam = 1;
  p.team.setLimits(alone);
  Pruner solo(space, p.team.limits());
  const PrunedSolution selfOnly = solo.prune(all);
  EXPECT_TRUE(validate(p, selfOnly.solution).valid());
  EXPECT_EQ(selfOnly.figures.assigned.size(), 3u);  // r3, r4, r5: the ones with their own f1
}

// The property that matters most: whatever the individual, its pruned solution passes the
// validator. Random genomes at several densities on random problems (relational types,
// relays, tight limits) and on the four applications.
TEST(Pruning, EveryPrunedIndividualIsValid) {
  int assignedSomewhere = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    Rng rng(seed);
    const Problem p = test::randomProblem(rng);
    const GenomeSpace space(p);
    Pruner pruner(space, p.team.limits());
    for (double rate : {0.3, 0.7, 1.0}) {
      const Genome g = randomGenome(space, rate, rate, rng);
      const PrunedSolution out = pruner.prune(g);
      const ValidationReport report = validate(p, out.solution);
      ASSERT_TRUE(report.valid()) << "seed " << seed << " rate " << rate << "\n" << dump(report);
      EXPECT_EQ(out.fulfilledTypes, std::count_if(out.solution.edges.begin(), out.solution.edges.end(),
                                                  [](const SolutionEdge& e) { return e.to.isGoal(); }));
      assignedSomewhere += !out.figures.assigned.empty();
    }
  }
  EXPECT_GT(assignedSomewhere, 300);  // the property is not vacuous
  for (Application app : {Application::A, Application::B, Application::C, Application::D}) {
    for (int robots : {5, 9}) {
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const Problem p = generateApplication(app, robots, seed);
        const GenomeSpace space(p);
        Pruner pruner(space, p.team.limits());
        Rng rng(seed * 31 + robots);
        for (double rate : {0.2, 0.8}) {
          const PrunedSolution out = pruner.prune(randomGenome(space, rate, rate, rng));
          const ValidationReport report = validate(p, out.solution);
          ASSERT_TRUE(report.valid()) << applicationInfo(app).letter << robots << " seed " << seed << "\n"
                                      << dump(report);
        }
      }
    }
  }
}

}  // namespace
}  // namespace sbcorla
