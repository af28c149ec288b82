// What EL's speed-ups rely on, checked against the straightforward computation: the dense
// memo answers as the keyed map does, duplicate genomes are found as a pairwise search
// finds them, pruning is a function of the genome alone (so copying an evaluation equals
// pruning again), and whole runs still give the traces of the implementation before them.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <vector>

#include "duplicate_genomes.hpp"
#include "eval_memo.hpp"
#include "feed_queue.hpp"
#include "pruning_tables.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/evolve/genome.hpp"
#include "sbcorla/evolve/genome_space.hpp"
#include "sbcorla/evolve/pruning.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "support/random_problem.hpp"

namespace sbcorla {
namespace {

using detail::Eval;
using detail::EvalMemo;
using detail::FlatMemo;
constexpr double kInfCost = detail::kInf;

Eval randomEval(Rng& rng) {
  Eval e{static_cast<double>(rng.below(100)) / 4, {}};
  for (std::size_t k = rng.below(4); k > 0; --k) e.deps.add(rng.below(8));
  return e;
}

bool sameEval(const Eval& a, const Eval& b) {
  if (a.cost != b.cost || a.deps.count != b.deps.count) return false;
  return std::equal(a.deps.items.begin(), a.deps.items.begin() + a.deps.count, b.deps.items.begin());
}

TEST(EvalMemo, DenseIndicesAndKeysAnswerAsAPlainMap) {
  Rng rng(7);
  EvalMemo memo;
  memo.resize(64);
  for (int round = 0; round < 50; ++round) {
    memo.clear();
    std::map<std::uint64_t, Eval> reference;  // key -> last put
    for (int op = 0; op < 400; ++op) {
      // Keys below 64 have a dense index (the key itself); the others go by key only.
      const std::uint64_t key = rng.below(2) ? rng.below(64) : 1000 + rng.below(64);
      const std::size_t index = key < 64 ? static_cast<std::size_t>(key) : EvalMemo::kNoIndex;
      if (rng.below(2)) {
        const Eval e = randomEval(rng);
        memo.put(index, key, e);
        reference[key] = e;
      } else {
        const auto hit = memo.find(index, key);
        const auto it = reference.find(key);
        ASSERT_EQ(hit.found, it != reference.end()) << "round " << round << " key " << key;
        if (hit.found) {
          EXPECT_TRUE(sameEval(hit.eval(), it->second)) << "round " << round << " key " << key;
        }
      }
    }
  }
}

TEST(FeedQueue, HandsOutFeedsAsAFullSortWouldAndDerivesOnlyWhatTheOrderNeeds) {
  Rng rng(11);
  for (int round = 0; round < 400; ++round) {
    // Feeds with small integer costs (ties are common), some that cannot be fed, some
    // already built; each pending one with a lower bound at most its cost.
    const std::size_t count = 1 + rng.below(12);
    std::vector<bool> exists(count);
    std::vector<double> cost(count), bound(count);
    detail::FeedQueue queue;
    for (std::size_t i = 0; i < count; ++i) {
      exists[i] = rng.below(5) == 0;
      cost[i] = rng.below(6) == 0 ? kInfCost : static_cast<double>(rng.below(6));
      bound[i] = cost[i] == kInfCost ? static_cast<double>(rng.below(8)) : cost[i] - static_cast<double>(rng.below(3));
      const detail::Feed feed{static_cast<std::uint32_t>(i), {static_cast<std::uint32_t>(i), kNoId, 0}};
      if (exists[i])
        queue.addExisting(feed);
      else
        queue.addPending(feed, bound[i]);
    }
    // The reference: everything derived, then sorted (built first, then cost, then as offered).
    std::vector<std::size_t> expected;
    for (std::size_t i = 0; i < count; ++i)
      if (exists[i] || cost[i] < kInfCost) expected.push_back(i);
    std::stable_sort(expected.begin(), expected.end(), [&](std::size_t a, std::size_t b) {
      if (exists[a] != exists[b]) return static_cast<bool>(exists[a]);
      return !exists[a] && cost[a] < cost[b];
    });
    std::vector<std::size_t> derived;
    const auto derive = [&](const detail::State& s) {
      derived.push_back(s.node);
      return cost[s.node];
    };
    std::vector<std::size_t> got;
    bool firstPending = true;
    while (const auto f = queue.next(derive)) {
      got.push_back(f->connection);
      if (!exists[f->connection] && firstPending) {
        firstPending = false;
        // Derived so far: the pending feeds whose (bound, order) comes before the first
        // handed out's (cost, order), and that one.
        const std::size_t first = f->connection;
        std::size_t before = 0;
        for (std::size_t i = 0; i < count; ++i)
          if (!exists[i] && i != first && (bound[i] < cost[first] || (bound[i] == cost[first] && i < first))) ++before;
        EXPECT_EQ(derived.size(), before + 1) << "round " << round;
      }
    }
    EXPECT_EQ(got, expected) << "round " << round;
    std::sort(derived.begin(), derived.end());
    EXPECT_TRUE(std::adjacent_find(derived.begin(), derived.end()) == derived.end())
        << "derived twice, round " << round;
  }
}

/// The cheapest derivation tree of every state (node, partner, budget) with every
/// connection present, by value iteration to the least fixpoint: the feeds of a state are
/// those spec section 3 allows (a teammate's own information only from its own send, an
/// input about the partner from a node about the partner, any partner where it is free).
std::vector<double> cheapestTrees(const GenomeSpace& space, const detail::PruningTables& tables, std::size_t budgets) {
  const Team& team = space.problem().team;
  const auto n = static_cast<RobotId>(team.robotCount());
  std::vector<double> value(tables.stateSlots(), kInfCost);
  const auto at = [&](std::uint32_t node, RobotId partner, std::size_t b) {
    if (!space.isRelational(node)) partner = kNoId;
    return value[tables.stateIndex({node, partner, static_cast<std::uint8_t>(b)})];
  };
  const auto anyPartner = [&](std::uint32_t node, std::size_t b) {
    double best = at(node, kNoId, b);
    for (RobotId q = 0; q < n; ++q) best = std::min(best, at(node, q, b));
    return best;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (std::uint32_t node = 0; node < space.schemaNodeCount(); ++node) {
      const GenomeNode& g = space.node(node);
      const Schema& schema = team.schema(g.schema);
      for (RobotId p = kNoId; p == kNoId || p < n; p = p == kNoId ? 0 : p + 1) {
        if (p != kNoId && !space.isRelational(node)) break;
        for (std::size_t b = 0; b < budgets; ++b) {
          double total = space.standaloneCost(node);
          if (g.role == Role::Receive) {
            double best = kInfCost;
            for (std::uint32_t c : space.incoming(node)) {
              if (b == 0) break;
              const std::uint32_t from = space.connection(c).from;
              const RobotId sender = space.node(from).robot;
              if (!team.isOther(schema.receive)) {
                if (team.isOther(schema.send)) best = std::min(best, at(from, g.robot, b - 1));
              } else if (!team.isOther(schema.send)) {
                if (sender == p) best = std::min(best, at(from, kNoId, b - 1));
              } else if (sender != p) {
                best = std::min(best, at(from, p, b - 1));
              }
            }
            total += best;
          } else {
            for (TypeId type : space.inputsOf(node)) {
              double best = kInfCost;
              for (std::uint32_t c : space.incoming(node)) {
                const Connection& conn = space.connection(c);
                if (conn.type != type) continue;
                best = std::min(best, team.isOther(type) ? at(conn.from, p, b) : anyPartner(conn.from, b));
              }
              total += best;
            }
          }
          double& v = value[tables.stateIndex({node, p, static_cast<std::uint8_t>(b)})];
          if (total < v) {
            v = total;
            changed = true;
          }
        }
      }
    }
  }
  return value;
}

TEST(PruningTables, StateBoundsNeverExceedTheCheapestDerivationTree) {
  std::vector<Problem> problems;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) problems.push_back(test::randomProblem(seed, 3, 7));
  for (Application app : {Application::A, Application::B, Application::C, Application::D})
    problems.push_back(generateApplication(app, 10, 1));
  std::size_t tighter = 0, tighterOnA = 0;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const Problem& p = problems[k];
    const GenomeSpace space(p);
    const detail::PruningTables tables(space, p.team.limits());
    ASSERT_GT(tables.stateSlots(), 0u);
    const std::size_t budgets = static_cast<std::size_t>(std::clamp(p.team.limits().maxSubteam, 1, 256));
    const std::vector<double> cheapest = cheapestTrees(space, tables, budgets);
    for (std::uint32_t node = 0; node < space.schemaNodeCount(); ++node)
      for (RobotId q = kNoId; q == kNoId || q < p.team.robotCount(); q = q == kNoId ? 0 : q + 1) {
        if (q != kNoId && !space.isRelational(node)) break;
        for (std::size_t b = 0; b < budgets; ++b) {
          const detail::State s{node, q, static_cast<std::uint8_t>(b)};
          const double bound = tables.lowerBound(s);
          const double tree = cheapest[tables.stateIndex(s)];
          EXPECT_LE(bound, tree) << "problem " << k << " node " << node << " partner " << q << " budget " << b;
          EXPECT_GE(bound, tables.lowerBound(node, s.budget));
          if (bound > tables.lowerBound(node, s.budget)) {
            ++tighter;
            if (k == 40) ++tighterOnA;
          }
        }
      }
  }
  // Not the node bound everywhere: on A, a position from a teammate costs what its own does.
  EXPECT_GT(tighterOnA, 0u);
  EXPECT_GT(tighter, tighterOnA);
}

TEST(FlatMemo, StopsGrowingAtItsCapacityAndStillUpdatesWhatItHolds) {
  // Capacity 600: the table grows 1024 -> 2048 slots at 512 entries, and is full at 1024 >= 600.
  FlatMemo<int> memo(600);
  for (std::uint64_t k = 0; k < 5000; ++k) memo.put(k, static_cast<int>(k));
  std::size_t held = 0;
  for (std::uint64_t k = 0; k < 5000; ++k)
    if (const int* v = memo.find(k)) {
      EXPECT_EQ(*v, static_cast<int>(k));
      ++held;
    }
  EXPECT_EQ(held, 1024u);  // what fits before the next doubling; the rest was forgotten
  EXPECT_TRUE(memo.find(3));
  memo.put(3, -3);  // a key it holds is updated when full
  EXPECT_EQ(*memo.find(3), -3);
  EXPECT_FALSE(memo.find(4999));
  memo.clear();  // and cleared, it takes new keys again
  memo.put(4999, 1);
  EXPECT_EQ(*memo.find(4999), 1);
}

TEST(FindEvaluated, PointsAtAnIdenticalGenomeExactlyWhenAPairwiseSearchFindsOne) {
  Rng rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    // Few connections, so that duplicates within and across populations are common.
    const std::size_t size = 3 + rng.below(70);
    const auto randomPopulation = [&](std::size_t count) {
      std::vector<Genome> out(count, Genome(size));
      for (Genome& g : out)
        for (std::uint32_t c = 0; c < size; ++c)
          if (rng.below(size > 8 ? 12 : 2) == 0) g.set(c);
      return out;
    };
    const std::vector<Genome> previous = randomPopulation(rng.below(30));
    const std::vector<Genome> current = randomPopulation(1 + rng.below(30));
    const auto sources = detail::findEvaluated(current, previous);
    ASSERT_EQ(sources.size(), current.size());
    for (std::size_t i = 0; i < current.size(); ++i) {
      const bool earlier = std::find(current.begin(), current.begin() + static_cast<std::ptrdiff_t>(i), current[i]) !=
                           current.begin() + static_cast<std::ptrdiff_t>(i);
      const bool before = std::find(previous.begin(), previous.end(), current[i]) != previous.end();
      using Kind = detail::EvaluationSource::Kind;
      switch (sources[i].kind) {
        case Kind::Fresh: EXPECT_FALSE(earlier || before) << "trial " << trial << " individual " << i; break;
        case Kind::Current:
          ASSERT_LT(sources[i].index, i);
          EXPECT_EQ(current[sources[i].index], current[i]);
          break;
        case Kind::Previous:
          ASSERT_LT(sources[i].index, previous.size());
          EXPECT_EQ(previous[sources[i].index], current[i]);
          break;
      }
      if (earlier || before) {
        EXPECT_NE(sources[i].kind, Kind::Fresh) << "trial " << trial << " individual " << i;
      }
    }
  }
}

void expectSamePruned(const PrunedSolution& a, const PrunedSolution& b, const std::string& what) {
  EXPECT_EQ(a.solution.nodes, b.solution.nodes) << what;
  EXPECT_EQ(a.solution.edges, b.solution.edges) << what;
  EXPECT_EQ(a.fulfilledTypes, b.fulfilledTypes) << what;
  EXPECT_EQ(a.figures.assigned, b.figures.assigned) << what;
  EXPECT_EQ(a.figures.cost, b.figures.cost) << what;
}

TEST(Pruning, IsAFunctionOfTheGenomeAloneWhateverWasPrunedBefore) {
  std::vector<Problem> problems;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) problems.push_back(test::randomProblem(seed, 3, 7));
  for (Application app : {Application::A, Application::B, Application::C, Application::D})
    problems.push_back(generateApplication(app, 12, 3));
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const Problem& p = problems[k];
    const GenomeSpace space(p);
    Rng rng(100 + k);
    std::vector<Genome> genomes;
    for (double rate : {0.3, 0.6, 0.9, 1.0}) genomes.push_back(randomGenome(space, rate, rate, rng));
    genomes.push_back(genomes[1]);  // a duplicate, as the elite or an uncrossed parent
    // One pruner in order, one fresh pruner per genome, one in reverse order: the memo
    // and scratch a pruner keeps between calls must never show in a result.
    Pruner inOrder(space, p.team.limits());
    std::vector<PrunedSolution> first;
    for (const Genome& g : genomes) first.push_back(inOrder.prune(g));
    Pruner reversed(space, p.team.limits());
    for (std::size_t i = genomes.size(); i-- > 0;) {
      Pruner fresh(space, p.team.limits());
      const std::string what = "problem " + std::to_string(k) + " genome " + std::to_string(i);
      expectSamePruned(fresh.prune(genomes[i]), first[i], what);
      expectSamePruned(reversed.prune(genomes[i]), first[i], what + " (reversed)");
    }
  }
}

TEST(Pruning, AStopDuringARobotsDerivationsCutsTheRunAndKeepsItValid) {
  const Problem p = generateApplication(Application::B, 12, 3);
  const GenomeSpace space(p);
  Rng rng(5);
  const Genome g = randomGenome(space, 1.0, 1.0, rng);
  Pruner pruner(space, p.team.limits());
  const PrunedSolution whole = pruner.prune(g);
  ASSERT_FALSE(whole.cut);
  ASSERT_FALSE(whole.figures.assigned.empty());
  // The stop is asked before robot 0 (no) and then inside its first derivations (yes):
  // the run stops there, not at the next robot.
  int asked = 0;
  const PrunedSolution stopped = pruner.prune(g, [&] { return ++asked >= 2; });
  EXPECT_TRUE(stopped.cut);
  EXPECT_EQ(asked, 2);
  EXPECT_TRUE(validate(p, stopped.solution).valid());
  EXPECT_TRUE(stopped.figures.assigned.empty());
  // And the pruner is whole again for the next genome.
  expectSamePruned(pruner.prune(g), whole, "after the stop");
}

/// One generation of a trace as the implementation before the speed-ups wrote it
/// (`sbcorla learn -g 6 --keep-going`): fitness and mean fitness to 6 decimals.
struct Row {
  double fitness, cost;
  std::size_t complexity, assigned, fulfilled;
  double mean;
};

void expectTrace(Application app, int robots, std::uint64_t seed, const std::vector<Row>& expected) {
  const Problem p = generateApplication(app, robots, seed);
  for (int threads : {1, 2}) {
    ElParams params;
    params.seed = seed;
    params.generations = 6;
    params.stopWhenComplete = false;
    params.threads = threads;
    ElSolver el(params);
    el.solve(p, Termination{});
    const auto& trace = el.trace();
    ASSERT_EQ(trace.size(), expected.size());
    for (std::size_t g = 0; g < trace.size(); ++g) {
      const std::string what = std::string(applicationInfo(app).letter) + std::to_string(robots) + " seed " +
                               std::to_string(seed) + " generation " + std::to_string(g) + " threads " +
                               std::to_string(threads);
      EXPECT_NEAR(trace[g].bestFitness, expected[g].fitness, 5e-7) << what;
      EXPECT_DOUBLE_EQ(trace[g].cost, expected[g].cost) << what;
      EXPECT_EQ(trace[g].complexity, expected[g].complexity) << what;
      EXPECT_EQ(trace[g].assigned, expected[g].assigned) << what;
      EXPECT_EQ(trace[g].fulfilledTypes, expected[g].fulfilled) << what;
      EXPECT_NEAR(trace[g].meanFitness, expected[g].mean, 5e-7) << what;
    }
  }
}

TEST(ElSolver, GivesTheTracesOfTheImplementationBeforeTheSpeedUpsOnCAndD) {
  expectTrace(Application::C, 10, 3,
              {{0.676, 41, 42, 9, 9, 0.594699},
               {0.676, 41, 42, 9, 9, 0.596957},
               {0.676, 41, 42, 9, 9, 0.595593},
               {0.676, 41, 42, 9, 9, 0.596593},
               {0.676, 41, 42, 9, 9, 0.596205},
               {0.676, 41, 42, 9, 9, 0.596931},
               {0.676, 41, 42, 9, 9, 0.598115}});
  expectTrace(Application::D, 10, 1,
              {{0.740, 57.8, 30, 10, 10, 0.662657},
               {0.740, 57.8, 30, 10, 10, 0.666711},
               {0.740, 57.8, 30, 10, 10, 0.671053},
               {0.740, 57.8, 30, 10, 10, 0.673168},
               {0.740, 57.8, 30, 10, 10, 0.675816},
               {0.740, 57.8, 30, 10, 10, 0.685221},
               {0.740, 57.8, 30, 10, 10, 0.688048}});
}

/// On A and B, deriving feeds only as far as their order needs (FeedQueue) and skipping
/// states by their own bounds changed some rankings: the memo then holds other results
/// when a later state is derived, and a derivation's cost depends on what the memo holds
/// (docs/evolve.md, "Pruning"). These traces were recorded with those changes; speed-ups
/// that only change speed keep them. Before them, A's generation 3 reached fitness 0.732
/// (cost 48, 34 edges); B's trace had other means but the same final fitness, 0.552.
TEST(ElSolver, GivesTheTracesRecordedWhenFeedCostsBecameLazyOnAAndB) {
  expectTrace(Application::A, 10, 1,
              {{0.726, 49.5, 37, 10, 10, 0.614901},
               {0.726, 49.5, 37, 10, 10, 0.616349},
               {0.726, 49.5, 37, 10, 10, 0.625467},
               {0.726, 49.5, 37, 10, 10, 0.631740},
               {0.726, 49.5, 37, 10, 10, 0.631351},
               {0.726, 49.5, 37, 10, 10, 0.635140},
               {0.726, 49.5, 37, 10, 10, 0.633293}});
  expectTrace(Application::B, 10, 2,
              {{0.526, 94, 117, 9, 29, 0.379992},
               {0.526, 94, 117, 9, 29, 0.397612},
               {0.526, 94, 117, 9, 29, 0.416592},
               {0.534, 90.2, 113, 9, 29, 0.426776},
               {0.534, 90.2, 113, 9, 29, 0.441816},
               {0.552, 98, 124, 10, 30, 0.448580},
               {0.552, 98, 124, 10, 30, 0.455620}});
}

}  // namespace
}  // namespace sbcorla
