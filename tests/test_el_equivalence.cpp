// What EL's speed-ups rely on, checked against the straightforward computation: the dense
// memo answers as the keyed map does, duplicate genomes are found as a pairwise search
// finds them, pruning is a function of the genome alone (so copying an evaluation equals
// pruning again), and whole runs still give the traces of the implementation before them.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "ascending_visit.hpp"
#include "duplicate_genomes.hpp"
#include "eval_memo.hpp"
#include "feed_queue.hpp"
#include "link_senders.hpp"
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
  Eval e{static_cast<double>(rng.below(100)) / 4, {}, {}};
  for (std::size_t k = rng.below(4); k > 0; --k) e.deps.add(rng.below(8));
  for (std::size_t k = rng.below(6); k > 0; --k) e.support.add(rng.below(16));
  return e;
}

template <std::size_t K>
bool sameItems(const detail::ItemSet<K>& a, const detail::ItemSet<K>& b) {
  return a.count == b.count && a.overflow == b.overflow &&
         std::equal(a.items.begin(), a.items.begin() + a.count, b.items.begin());
}

bool sameEval(const Eval& a, const Eval& b) {
  return a.cost == b.cost && sameItems(a.deps, b.deps) && sameItems(a.support, b.support);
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
      if (cost[i] == kInfCost)  // a feed that cannot be fed may be known for one, or not
        bound[i] = rng.below(2) ? kInfCost : static_cast<double>(rng.below(8));
      else
        bound[i] = cost[i] - static_cast<double>(rng.below(3));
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
    for (std::size_t i : derived)
      EXPECT_LT(bound[i], kInfCost) << "derived a feed known to be unfeedable, round " << round;
    std::sort(derived.begin(), derived.end());
    EXPECT_TRUE(std::adjacent_find(derived.begin(), derived.end()) == derived.end())
        << "derived twice, round " << round;
  }
}

/// The cheapest derivation of a state by plain recursion that remembers every item on the
/// path (no item derived from itself), with the feeds spec section 3 allows and the genome
/// has: a teammate's own information only from that teammate's send, an input about the
/// partner from a node about the partner, a free partner among the robots that link in.
class ReferenceCosts {
 public:
  ReferenceCosts(const GenomeSpace& space, const detail::PruningTables& tables, const Genome& genome)
      : space_(space), team_(space.problem().team), tables_(tables), genome_(genome), senders_(team_.robotCount()) {
    genome.forEach([&](std::uint32_t c) {
      if (c < space.linkBegin()) return;
      auto& list = senders_[space.node(space.connection(c).to).robot];
      const RobotId from = space.node(space.connection(c).from).robot;
      if (std::find(list.begin(), list.end(), from) == list.end()) list.push_back(from);
    });
  }
  /// The cheapest derivation of `s` that uses none of the items of `path` (those being
  /// derived around it) and never derives an item from itself.
  double cost(const detail::State& s, std::vector<std::uint64_t> path = {}) { return derive(s, path); }

 private:
  double derive(const detail::State& s, std::vector<std::uint64_t>& path) {
    const std::uint64_t item = tables_.itemOf(s);
    if (std::find(path.begin(), path.end(), item) != path.end()) return kInfCost;
    std::vector<std::uint64_t> sorted = path;
    std::sort(sorted.begin(), sorted.end());
    const auto key = std::make_pair(detail::stateKey(s), sorted);
    if (const auto it = memo_.find(key); it != memo_.end()) return it->second;
    path.push_back(item);
    const GenomeNode& g = space_.node(s.node);
    double total = space_.standaloneCost(s.node);
    const auto below = static_cast<std::uint8_t>(s.budget - 1);
    if (g.role == Role::Receive) {
      const Schema& schema = team_.schema(g.schema);
      double best = kInfCost;
      for (std::uint32_t c : space_.incoming(s.node)) {
        if (s.budget == 0 || !genome_.has(c)) continue;
        const std::uint32_t from = space_.connection(c).from;
        const RobotId sender = space_.node(from).robot;
        if (!team_.isOther(schema.receive)) {
          if (team_.isOther(schema.send)) best = std::min(best, derive({from, g.robot, below}, path));
        } else if (!team_.isOther(schema.send)) {
          if (sender == s.partner) best = std::min(best, derive({from, kNoId, below}, path));
        } else if (sender != s.partner) {
          best = std::min(best, derive({from, s.partner, below}, path));
        }
      }
      total += best;
    } else {
      for (TypeId type : space_.inputsOf(s.node)) {
        double best = kInfCost;
        for (std::uint32_t c : space_.incoming(s.node)) {
          const Connection& conn = space_.connection(c);
          if (conn.type != type || !genome_.has(c)) continue;
          if (!space_.isRelational(conn.from)) {
            best = std::min(best, derive({conn.from, kNoId, s.budget}, path));
          } else if (team_.isOther(type)) {
            best = std::min(best, derive({conn.from, s.partner, s.budget}, path));
          } else {
            for (RobotId q : senders_[g.robot]) best = std::min(best, derive({conn.from, q, s.budget}, path));
          }
        }
        total += best;
      }
    }
    path.pop_back();
    memo_[key] = total;
    return total;
  }

  const GenomeSpace& space_;
  const Team& team_;
  const detail::PruningTables& tables_;
  const Genome& genome_;
  std::vector<std::vector<RobotId>> senders_;
  std::map<std::pair<std::uint64_t, std::vector<std::uint64_t>>, double> memo_;
};

/// Small problems where the brute force stays small: random teams of 3-5 robots and A-D.
std::vector<Problem> smallProblems() {
  std::vector<Problem> problems;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) problems.push_back(test::randomProblem(seed, 3, 5));
  for (Application app : {Application::A, Application::B, Application::C, Application::D})
    problems.push_back(generateApplication(app, 5, 1));
  return problems;
}

/// Calls f(state) for every state the pruning can derive: each schema node, with each
/// partner when it takes one, each budget below MSS.
template <class F>
void forEachState(const Problem& p, const GenomeSpace& space, F&& f) {
  const int budgets = std::clamp(p.team.limits().maxSubteam, 1, 256);
  for (std::uint32_t node = 0; node < space.schemaNodeCount(); ++node)
    for (RobotId q = kNoId; q == kNoId || q < p.team.robotCount(); q = q == kNoId ? 0 : q + 1) {
      if (q != kNoId && !space.isRelational(node)) break;
      if (q == kNoId && space.isRelational(node)) continue;  // never derived without a partner
      for (int b = 0; b < budgets; ++b) f(detail::State{node, q, static_cast<std::uint8_t>(b)});
    }
}

TEST(Pruning, DerivationCostsAreTheCheapestDerivationsThatNeverUseTheirOwnItem) {
  const std::vector<Problem> problems = smallProblems();
  std::size_t finite = 0, compared = 0;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const Problem& p = problems[k];
    const GenomeSpace space(p);
    const detail::PruningTables tables(space, p.team.limits());
    Pruner pruner(space, p.team.limits());
    Rng rng(300 + k);
    for (double rate : {0.5, 0.8, 1.0}) {
      const Genome g = randomGenome(space, rate, rate, rng);
      ReferenceCosts reference(space, tables, g);
      std::vector<detail::State> states;
      forEachState(p, space, [&](const detail::State& s) { states.push_back(s); });
      // Asked in turn with one memo, as the pruning asks (whatever was derived before must
      // not show), and in reverse order.
      for (int pass = 0; pass < 2; ++pass) {
        std::vector<Pruner::DerivationQuery> queries;
        for (const detail::State& s : states) queries.push_back({s.node, s.partner, s.budget});
        const std::vector<double> got = pruner.derivationCosts(g, queries);
        for (std::size_t i = 0; i < states.size(); ++i) {
          const detail::State& s = states[i];
          const double expected = reference.cost(s);
          ++compared;
          if (expected < kInfCost) ++finite;
          EXPECT_EQ(got[i], expected) << "problem " << k << " rate " << rate << " node " << s.node << " partner "
                                      << s.partner << " budget " << int{s.budget} << " pass " << pass;
        }
        std::reverse(states.begin(), states.end());
      }
    }
  }
  EXPECT_GT(finite, compared / 4);  // not a comparison of infinities

  // Misuse is refused: a genome of another space, a node that is not a schema node, a
  // relational node without a partner, a negative budget.
  const Problem& p = problems.front();
  const GenomeSpace space(p);
  Pruner pruner(space, p.team.limits());
  const Genome g(space.connectionCount());
  EXPECT_THROW(pruner.prune(Genome(space.connectionCount() + 1)), std::invalid_argument);
  EXPECT_THROW(pruner.derivationCosts(Genome(3), {}), std::invalid_argument);
  EXPECT_THROW(pruner.derivationCosts(g, {{static_cast<std::uint32_t>(space.schemaNodeCount()), kNoId, 0}}),
               std::out_of_range);
  EXPECT_THROW(pruner.derivationCosts(g, {{0, kNoId, -1}}), std::out_of_range);
  for (std::uint32_t node = 0; node < space.schemaNodeCount(); ++node)
    if (space.isRelational(node)) {
      EXPECT_THROW(pruner.derivationCosts(g, {{node, kNoId, 0}}), std::out_of_range);
      break;
    }
}

TEST(Pruning, DerivationCostsWithManySendersAreTheCheapestDerivations) {
  // With more than 16 candidate groups (a receive fed by ~20 senders), the pruning visits
  // them by tiers of equal bounds (AscendingVisit): the costs must still be the
  // reference's. A-D at 18 robots, every state up to budget 1, ascending and descending.
  std::size_t compared = 0, finite = 0;
  for (Application app : {Application::A, Application::B, Application::C, Application::D}) {
    const Problem p = generateApplication(app, 18, 3);
    const int maxBudget = 1;  // the reference at budget 2 takes many seconds
    const GenomeSpace space(p);
    const detail::PruningTables tables(space, p.team.limits());
    Pruner pruner(space, p.team.limits());
    Rng rng(77);
    // Every link present, so that a receive has all 17 senders; local connections thinned.
    const Genome g = randomGenome(space, 0.9, 1.0, rng);
    ReferenceCosts reference(space, tables, g);
    std::vector<Pruner::DerivationQuery> queries;
    std::vector<detail::State> states;
    forEachState(p, space, [&](const detail::State& s) {
      if (s.budget > maxBudget) return;
      states.push_back(s);
      queries.push_back({s.node, s.partner, s.budget});
    });
    for (int pass = 0; pass < 2; ++pass) {
      const std::vector<double> got = pruner.derivationCosts(g, queries);
      for (std::size_t i = 0; i < states.size(); ++i) {
        const double expected = reference.cost(states[i]);
        ++compared;
        if (expected < kInfCost) ++finite;
        ASSERT_EQ(got[i], expected) << "app " << int(app) << " node " << states[i].node << " partner "
                                    << states[i].partner << " budget " << int{states[i].budget} << " pass " << pass;
      }
      std::reverse(states.begin(), states.end());
      std::reverse(queries.begin(), queries.end());
    }
  }
  EXPECT_GT(finite, compared / 4);
}

TEST(PruningTables, BoundsNeverExceedTheCheapestDerivation) {
  const std::vector<Problem> problems = smallProblems();
  std::size_t tighter = 0, tighterOnA = 0;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const Problem& p = problems[k];
    const GenomeSpace space(p);
    const detail::PruningTables tables(space, p.team.limits());
    ASSERT_GT(tables.stateSlots(), 0u);
    Genome all(space.connectionCount());  // every connection: any genome costs at least this
    for (std::uint32_t c = 0; c < space.connectionCount(); ++c) all.set(c);
    ReferenceCosts reference(space, tables, all);
    forEachState(p, space, [&](const detail::State& s) {
      const double cheapest = reference.cost(s);
      const double node = tables.lowerBound(s.node, s.budget);
      const double state = tables.lowerBound(s);
      EXPECT_LE(node, cheapest) << "problem " << k << " node " << s.node << " budget " << int{s.budget};
      EXPECT_LE(state, cheapest) << "problem " << k << " node " << s.node << " partner " << s.partner << " budget "
                                 << int{s.budget};
      EXPECT_GE(state, node);
      if (state > node) {
        ++tighter;
        if (k == problems.size() - 4) ++tighterOnA;
      }
    });
  }
  // Not the node bound everywhere: on A, a position from a teammate costs what its own does.
  EXPECT_GT(tighterOnA, 0u);
  EXPECT_GT(tighter, tighterOnA);
}

TEST(PruningTables, BoundsForAConsumerNeverExceedTheCheapestDerivationForIt) {
  // Derived for a consumer, a state may not use the consumer's item (it is in progress):
  // a feed's bound into a node making its robot's own information, and a send's bound
  // into a receive making the receiver's own, are bounds under that restriction.
  const std::vector<Problem> problems = smallProblems();
  std::size_t feedsTighterOnA = 0, sendsTighterOnA = 0, sends = 0;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const Problem& p = problems[k];
    const GenomeSpace space(p);
    const detail::PruningTables tables(space, p.team.limits());
    Genome all(space.connectionCount());
    for (std::uint32_t c = 0; c < space.connectionCount(); ++c) all.set(c);
    ReferenceCosts reference(space, tables, all);
    const bool onA = k == problems.size() - 4;
    const auto budgets = static_cast<std::uint8_t>(std::clamp(p.team.limits().maxSubteam, 1, 256));
    for (std::uint32_t c = 0; c < space.linkBegin(); ++c) {
      const Connection& conn = space.connection(c);
      if (conn.to >= space.schemaNodeCount()) continue;  // into a goal: no item in progress
      for (std::uint8_t b = 0; b < budgets; ++b) {
        const std::uint64_t consumer = tables.itemOf({conn.to, 0, b});
        double cheapest = kInfCost;  // over the partners the source may take
        for (RobotId q = 0; q < p.team.robotCount(); ++q)
          cheapest =
              std::min(cheapest, reference.cost({conn.from, space.isRelational(conn.from) ? q : kNoId, b}, {consumer}));
        EXPECT_LE(tables.feedBound(c, b), cheapest) << "problem " << k << " connection " << c << " budget " << int{b};
        EXPECT_GE(tables.feedBound(c, b), tables.lowerBound(conn.from, b));
        if (onA && tables.feedBound(c, b) > tables.lowerBound(conn.from, b)) ++feedsTighterOnA;
      }
    }
    forEachState(p, space, [&](const detail::State& s) {
      const GenomeNode& g = space.node(s.node);
      EXPECT_GE(tables.lowerBoundForConsumer(s), tables.lowerBound(s));
      if (g.role != Role::Send || s.partner == kNoId || p.team.isOther(p.team.schema(g.schema).receive)) return;
      const std::uint32_t receive = space.find(s.partner, g.schema, Role::Receive);
      if (receive == kNoId || s.budget + 1 >= budgets) return;
      ++sends;
      const std::uint64_t receiver = tables.itemOf({receive, kNoId, static_cast<std::uint8_t>(s.budget + 1)});
      EXPECT_LE(tables.lowerBoundForConsumer(s), reference.cost(s, {receiver}))
          << "problem " << k << " node " << s.node << " partner " << s.partner << " budget " << int{s.budget};
      if (onA && tables.lowerBoundForConsumer(s) > tables.lowerBound(s)) ++sendsTighterOnA;
    });
  }
  // On A: ps3 feeding ps4 needs the position ps4 makes; a teammate's cs_other send may not
  // relay the receiver's own position back to it.
  EXPECT_GT(feedsTighterOnA, 0u);
  EXPECT_GT(sendsTighterOnA, 0u);
  EXPECT_GT(sends, 0u);
}

TEST(PruningTables, AnOwnPositionNeverComesFromItselfOnA) {
  // A's ps4 derives a robot's own position f1 from a teammate's (f2) and where that
  // teammate is (f3). Without a link, f2 can only be computed by ps3 from the robot's own
  // f1: so at budget 0, ps4 has no derivation at all, and with one link it has.
  const Problem p = generateApplication(Application::A, 6, 1);
  const GenomeSpace space(p);
  const detail::PruningTables tables(space, p.team.limits());
  const std::optional<SchemaId> ps4 = p.team.findSchema("ps4");
  ASSERT_TRUE(ps4);
  std::size_t seen = 0, withALink = 0;
  for (std::uint32_t node = 0; node < space.schemaNodeCount(); ++node) {
    if (space.node(node).schema != *ps4) continue;
    ++seen;
    EXPECT_EQ(tables.lowerBound(node, 0), kInfCost) << "node " << node;
    if (tables.lowerBound(node, 1) < kInfCost) ++withALink;
  }
  EXPECT_GT(seen, 0u);
  EXPECT_GT(withALink, 0u);
}

TEST(AscendingVisit, VisitsAsAStableSortWouldUntilNoBoundLeftCanWin) {
  // Items with a bound and a cost at least that bound; the visit keeps the cheapest cost
  // seen and goes on while the next bound is below it, as the pruning's candidates do.
  // Few items (insertion sort), many with few distinct bounds (tiers), many with many
  // (tiers, then the rest sorted); the visit may grow the vector, as nested searches do.
  struct Item {
    double bound, cost;
    std::uint32_t order;
  };
  Rng rng(5);
  std::size_t tiersPassed = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const std::size_t n = trial % 3 == 0 ? rng.below(17) : 17 + rng.below(120);
    const std::size_t distinct = trial % 2 == 0 ? 1 + rng.below(4) : 1 + rng.below(60);
    std::vector<Item> items(3);  // [0, 3) belong to an enclosing visit
    for (std::size_t i = 0; i < n; ++i) {
      const double bound = static_cast<double>(rng.below(distinct));
      // Mostly unfeedable in a third of the trials: the visit then goes deep.
      const double cost =
          rng.uniform() < (trial % 3 == 2 ? 0.95 : 0.3) ? kInfCost : bound + static_cast<double>(rng.below(3));
      items.push_back({bound, cost, static_cast<std::uint32_t>(i)});
    }
    std::vector<Item> sorted(items.begin() + 3, items.end());
    std::stable_sort(sorted.begin(), sorted.end(), [](const Item& a, const Item& b) { return a.bound < b.bound; });
    std::vector<std::uint32_t> want;
    double best = kInfCost;
    for (const Item& it : sorted) {
      if (!(it.bound < best)) break;
      want.push_back(it.order);
      best = std::min(best, it.cost);
    }
    std::vector<std::uint32_t> got;
    std::vector<double> boundsSeen;
    double found = kInfCost;
    detail::visitAscending(
        items, 3, items.size(), [&](double bound) { return bound < found; },
        [&](std::size_t i) {
          const Item it = items[i];
          got.push_back(it.order);
          boundsSeen.push_back(it.bound);
          found = std::min(found, it.cost);
          for (int k = 0; k < 40; ++k) items.push_back({0, 0, 0});  // a nested search's room
          items.resize(items.size() - 40);
        });
    ASSERT_EQ(got, want) << "trial " << trial << " n " << n << " distinct " << distinct;
    ASSERT_EQ(found, best);
    if (std::set<double>(boundsSeen.begin(), boundsSeen.end()).size() > 8 && n > 16) ++tiersPassed;
  }
  EXPECT_GT(tiersPassed, 50u);  // the sorted rest after 8 tiers was reached
}

TEST(LinkSenders, AreTheRobotsWithAPresentLinkIntoEachRobot) {
  // Reference: every present link, one by one. Teams of 3-5 random robots (some without a
  // channel, so a send's links skip robots), A-D at 70 and 130 robots (several 64-robot
  // blocks, a partial last one), densities from none to all.
  std::vector<Problem> problems = smallProblems();
  for (Application app : {Application::A, Application::B, Application::C, Application::D})
    for (int n : {70, 130}) problems.push_back(generateApplication(app, n, 2));
  std::size_t checked = 0, set = 0;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const Problem& p = problems[k];
    const GenomeSpace space(p);
    detail::LinkSenders senders(space);
    Rng rng(900 + k);
    for (double rate : {0.0, 0.3, 0.8, 1.0}) {
      const Genome g = randomGenome(space, rate, rate, rng);
      senders.read(g);
      const std::size_t n = p.team.robotCount();
      std::vector<std::vector<char>> want(n, std::vector<char>(n, 0));
      g.forEach([&](std::uint32_t c) {
        if (c >= space.linkBegin())
          want[space.node(space.connection(c).to).robot][space.node(space.connection(c).from).robot] = 1;
      });
      for (RobotId r = 0; r < n; ++r) {
        const auto row = senders.of(r);
        ASSERT_EQ(row.size(), (n + 63) / 64);
        for (RobotId j = 0; j < row.size() * 64; ++j) {
          const bool got = (row[j / 64] >> (j % 64)) & 1;
          ASSERT_EQ(got, j < n && want[r][j] != 0)
              << "problem " << k << " rate " << rate << " robot " << r << " sender " << j;
          set += got ? 1 : 0;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_GT(set, 10000u);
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

/// On A and B the traces changed when derivation costs became exact: a memoised result is
/// no longer reused inside a derivation of an item it used itself (before, a state's cost
/// could depend on what had been derived before it). These traces were recorded then;
/// speed-ups that only change speed keep them. Before it, A reached fitness 0.732 at
/// generation 3 (cost 48, 34 edges) and B ended at 0.552.
TEST(ElSolver, GivesTheTracesOfExactDerivationCostsOnAAndB) {
  expectTrace(Application::A, 10, 1,
              {{0.726, 49.5, 37, 10, 10, 0.614887},
               {0.726, 49.5, 37, 10, 10, 0.616879},
               {0.726, 49.5, 37, 10, 10, 0.624191},
               {0.726, 49.5, 37, 10, 10, 0.631467},
               {0.732, 50, 34, 10, 10, 0.636329},
               {0.732, 50, 34, 10, 10, 0.637120},
               {0.732, 50, 34, 10, 10, 0.645244}});
  expectTrace(Application::B, 10, 2,
              {{0.526, 94, 117, 9, 29, 0.379968},
               {0.526, 94, 117, 9, 29, 0.398580},
               {0.526, 94, 117, 9, 29, 0.419012},
               {0.552, 97.7, 124, 10, 30, 0.428940},
               {0.558, 95.7, 121, 10, 30, 0.438272},
               {0.558, 95.7, 121, 10, 30, 0.443264},
               {0.564, 88.7, 118, 10, 30, 0.449280}});
}

}  // namespace
}  // namespace sbcorla
