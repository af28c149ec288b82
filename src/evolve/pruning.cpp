#include "sbcorla/evolve/pruning.hpp"

#include <algorithm>
#include <array>
#include <deque>
#include <functional>
#include <iterator>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "ascending_visit.hpp"
#include "eval_memo.hpp"
#include "feed_queue.hpp"
#include "genome_bounds.hpp"
#include "link_senders.hpp"
#include "pruning_state.hpp"
#include "pruning_tables.hpp"
#include "sbcorla/model/growing_solution.hpp"
#include "sbcorla/model/task.hpp"

namespace sbcorla {

namespace {

constexpr RobotId kAny = kNoId - 1;                   // a goal's `other` input: any robot but its own
constexpr std::uint64_t kMaxEvaluations = 4'000'000;  // per individual; beyond it, nothing new is derivable
constexpr std::uint32_t kMaxBuildSteps = 4'000;       // per goal type, bounds backtracking in build()
constexpr std::uint64_t kStopCheckEvaluations = 1 << 14;

using detail::demandKey;
using detail::instanceKey;
using detail::kInf;
using detail::Partners;
using detail::State;
using detail::stateKey;

using detail::Eval;
using detail::visitAscending;

}  // namespace

struct Pruner::Impl {
  const GenomeSpace& space;
  const Team& team;
  TeamLimits limits;
  const Genome* genome = nullptr;

  // Derivation costs, memoised; an item (robot, type, subject) is never derived from itself.
  detail::EvalMemo stateMemo, demandMemo;
  const std::function<bool()>* stop_ = nullptr;  // during run()
  bool stopped_ = false;                         // the stop came during a robot's derivations
  const detail::PruningTables tables;
  std::vector<std::uint64_t> inProgress;  // items being derived (a short stack)
  std::uint64_t evaluations = 0;
  detail::LinkSenders senders;  // robots with a present link into each robot

  // The solution under construction and what rollback needs.
  GrowingSolution<std::uint64_t> grown;
  std::vector<std::uint64_t> building;                     // instances on the build stack (a short one)
  std::vector<std::pair<std::uint32_t, TypeId>> fedStack;  // the feeds of the instances being built
  std::vector<std::uint32_t> builtNodes;                   // the genome node of each instance built
  std::vector<std::uint32_t> builtOfNode;                  // instances built per genome node: most have none
  std::vector<std::vector<RobotId>> subteam;               // MSS: robots feeding each goal, in the order they joined
  RobotId current = kNoId;                                 // robot whose goal is being served
  std::uint32_t buildSteps = 0;

  struct Run {  // candidates of one feed: a node and budget, several partners
    double bound;
    std::uint32_t node;
    std::uint32_t order;  // offered as the order-th of its call
    std::uint8_t budget;
    Partners partners;
  };
  std::vector<Run> runs;  // candidate stack shared by nested calls: [0, runTop)
  std::size_t runTop = 0;
  std::deque<detail::FeedQueue> queues;  // build's feed queues, one per depth (references stay put)
  std::size_t queuesTaken = 0;

  detail::GenomeBounds genomeBound;  // per genome: see there

  Impl(const GenomeSpace& s, TeamLimits l)
      : space(s), team(s.problem().team), limits(l), tables(s, l), senders(s), genomeBound(s, tables) {
    stateMemo.resize(tables.stateSlots());
    demandMemo.resize(tables.demandSlots());
  }

  /// The cheapest of the candidates `forEachGroup` offers, visited by ascending lower
  /// bound and stopping at the first whose bound cannot beat the best found.
  template <class ForEachGroup>
  Eval cheapest(ForEachGroup&& forEachGroup) {
    const std::size_t base = runTop;
    forEachGroup([&](std::uint32_t, std::uint32_t node, std::uint8_t budget, const Partners& partners) {
      double lb = genomeBound(node, budget);
      // One partner (a link's sender, an input about the partner): its state's own bound
      // orders the candidates better.
      if (partners.kind == Partners::Kind::One && lb < kInf)
        lb = std::max(lb, tables.lowerBoundForConsumer(State{node, partners.robot, budget}));
      if (lb < kInf && !partners.empty()) {
        if (runTop == runs.size()) runs.resize(std::max<std::size_t>(64, 2 * runs.size()));
        runs[runTop] = {lb, node, static_cast<std::uint32_t>(runTop - base), budget, partners};
        ++runTop;
      }
    });
    // A group's candidates share its bound: visiting the groups by (bound, order) visits
    // the candidates as a stable sort of them would, without expanding groups never
    // reached.
    Eval best{kInf, {}, {}};
    visitAscending(
        runs, base, runTop, [&](double bound) { return bound < best.cost; },
        [&](std::size_t r) {
          const Run run = runs[r];  // a copy: evalState may grow (reallocate) the stack above it
          run.partners.forEach([&](RobotId p) {
            if (!(run.bound < best.cost)) return false;
            // The state's own bound skips partners that cannot win (A-100: 10,400 -> 5,700
            // derivations per individual).
            const State s{run.node, p, run.budget};
            if (tables.lowerBoundForConsumer(s) < best.cost) takeMin(best, evalState(s));
            return true;
          });
        });
    runTop = base;
    return best;
  }

  [[nodiscard]] RobotId robotOf(std::uint32_t node) const { return space.node(node).robot; }
  [[nodiscard]] bool isOther(TypeId type) const { return tables.isOther(type); }
  [[nodiscard]] std::span<const TypeId> inputsOf(std::uint32_t node) const { return tables.inputsOf(node); }

  // ---- candidates ------------------------------------------------------------------

  /// Feeds of input `type` of `consumer` whose output is about `subject` (kAny: any robot
  /// but the consumer's), as g(connection, node, budget, partners) per connection.
  template <class G>
  void forEachLocalFeedGroup(std::uint32_t consumer, TypeId type, RobotId subject, std::uint8_t budget, G&& g) const {
    const RobotId r = robotOf(consumer);
    const bool other = isOther(type);
    for (std::uint32_t c : space.incoming(consumer)) {
      const Connection& conn = space.connection(c);
      if (conn.type != type || !genome->has(c)) continue;
      if (!space.isRelational(conn.from)) {
        g(c, conn.from, budget, Partners::one(kNoId));
      } else if (other && subject != kAny) {
        g(c, conn.from, budget, Partners::one(subject));
      } else {
        // The partner is free: a node whose output is its own robot's takes a robot that
        // links to it; a goal asking for information about "another robot" likewise, or
        // any robot when none links to it.
        const Partners from = Partners::set(senders.of(r));
        if (!from.empty() || !space.node(consumer).isGoal()) {
          g(c, conn.from, budget, from);
        } else {
          g(c, conn.from, budget, Partners::allBut(r, static_cast<RobotId>(team.robotCount())));
        }
      }
    }
  }

  /// Links into the receive instance `s` that deliver the right subject (spec section 3,
  /// link rule): a `self` receive type must carry information about the receiver, an
  /// `other` one information about the receive node's partner.
  template <class F>
  void forEachLinkFeed(const State& s, F&& f) const {
    const RobotId r = robotOf(s.node);
    const SchemaId c = space.node(s.node).schema;
    const Schema& schema = team.schema(c);
    const bool sendOther = isOther(schema.send);
    const auto below = static_cast<std::uint8_t>(s.budget - 1);
    if (!isOther(schema.receive)) {
      if (!sendOther) return;  // the sender's own information can never be the receiver's
      for (std::uint32_t conn : space.incoming(s.node))
        if (genome->has(conn)) f(conn, State{space.connection(conn).from, r, below});
      return;
    }
    const RobotId p = s.partner;
    if (!sendOther) {  // the sender's own information: only p can send it
      const std::uint32_t send = space.find(p, c, Role::Send);
      const std::uint32_t conn = send == kNoId ? kNoId : space.findConnection(send, s.node);
      if (conn != kNoId && genome->has(conn)) f(conn, State{send, kNoId, below});
      return;
    }
    for (std::uint32_t conn : space.incoming(s.node)) {
      const std::uint32_t send = space.connection(conn).from;
      if (genome->has(conn) && robotOf(send) != p) f(conn, State{send, p, below});
    }
  }

  /// The same links as groups of one partner, g(connection, node, budget, partners).
  template <class G>
  void linkFeedGroups(const State& s, G&& g) const {
    forEachLinkFeed(s, [&](std::uint32_t c, const State& st) { g(c, st.node, st.budget, Partners::one(st.partner)); });
  }

  // ---- derivation costs ------------------------------------------------------------

  [[nodiscard]] bool deriving(std::uint64_t item) const {
    return std::find(inProgress.begin(), inProgress.end(), item) != inProgress.end();
  }

  /// Whether a memoised result holds here: every item it was cut at is being derived,
  /// and no item its derivation uses is (that would derive an item from itself).
  [[nodiscard]] bool valid(const detail::EvalMemo::Hit& hit) const {
    if (hit.deps) {
      if (hit.deps->overflow) return false;
      for (std::uint8_t i = 0; i < hit.deps->count; ++i)
        if (!deriving(hit.deps->items[i])) return false;
    }
    if (hit.support)
      for (std::uint8_t i = 0; i < hit.support->count; ++i)
        if (deriving(hit.support->items[i])) return false;
    return true;
  }

  template <class Compute>
  Eval memoised(detail::EvalMemo& memo, std::size_t index, std::uint64_t key, Compute&& compute) {
    if (const auto hit = memo.find(index, key); hit.found && valid(hit)) return hit.eval();
    // The stop is asked every kStopCheckEvaluations too: one robot's derivations on B-1000
    // took more than a second.
    if (stop_ && !stopped_ && evaluations % kStopCheckEvaluations == 0 && (*stop_)()) stopped_ = true;
    if (stopped_ || ++evaluations > kMaxEvaluations) {
      Eval none{kInf, {}, {}};
      none.deps.overflow = true;
      return none;
    }
    Eval result = compute();
    if (!result.deps.overflow && !result.support.overflow) memo.put(index, key, result);
    return result;
  }

  static void takeMin(Eval& best, const Eval& e) {
    if (e.cost < best.cost) {
      best.cost = e.cost;
      best.support = e.support;
    }
    best.deps.merge(e.deps);
  }

  Eval feeds(std::uint32_t consumer, TypeId type, RobotId subject, std::uint8_t budget) {
    return cheapest([&](auto&& g) { forEachLocalFeedGroup(consumer, type, subject, budget, g); });
  }

  /// Inputs about the consumer's own robot (and goal inputs) do not depend on the
  /// consumer's partner: memoised per (consumer, input, budget).
  Eval demand(std::uint32_t consumer, std::size_t slot, std::uint8_t budget) {
    return memoised(demandMemo, tables.demandIndex(consumer, slot, budget), demandKey(consumer, slot, budget), [&] {
      const TypeId type = inputsOf(consumer)[slot];
      const RobotId subject = isOther(type) ? kAny : robotOf(consumer);
      return feeds(consumer, type, subject, budget);
    });
  }

  Eval evalState(const State& s) {
    const std::uint64_t item = tables.itemOf(s);
    if (deriving(item)) {
      Eval cut{kInf, {}, {}};
      cut.deps.add(item);
      return cut;
    }
    // A node without inputs costs what it costs, without a memo entry (A-100: a tenth of the derivations).
    if (inputsOf(s.node).empty() && space.node(s.node).role != Role::Receive) {
      Eval leaf{space.standaloneCost(s.node), {}, {}};
      leaf.support.add(item);
      return leaf;
    }
    return memoised(stateMemo, tables.stateIndex(s), stateKey(s), [&] {
      inProgress.push_back(item);
      Eval total{space.standaloneCost(s.node), {}, {}};
      total.support.add(item);
      const auto add = [&](const Eval& e) {
        total.cost += e.cost;
        total.deps.merge(e.deps);
        total.support.merge(e.support);
      };
      if (space.node(s.node).role == Role::Receive) {
        if (s.budget == 0) {
          total.cost = kInf;
        } else {
          add(cheapest([&](auto&& g) { linkFeedGroups(s, g); }));
        }
      } else {
        const auto inputs = inputsOf(s.node);
        for (std::size_t slot = 0; slot < inputs.size() && total.cost < kInf; ++slot)
          add(isOther(inputs[slot]) ? feeds(s.node, inputs[slot], s.partner, s.budget)
                                    : demand(s.node, slot, s.budget));
      }
      inProgress.pop_back();
      total.deps.remove(item);
      if (total.cost == kInf) total.support.clear();  // no derivation: nothing it uses
      return total;
    });
  }

  // ---- building the solution -------------------------------------------------------

  struct Checkpoint {
    GrowingSolution<std::uint64_t>::Checkpoint grown;
    std::size_t subteam;  // the current goal's sub-team only grows between a mark and its rollback
  };

  Checkpoint mark() const { return {grown.mark(), subteam[current].size()}; }

  void rollback(const Checkpoint& cp) {
    for (std::size_t i = cp.grown.nodes; i < builtNodes.size(); ++i) --builtOfNode[builtNodes[i]];
    builtNodes.resize(cp.grown.nodes);
    grown.rollback(cp.grown);
    subteam[current].resize(cp.subteam);
  }

  /// Adds `robots` to the current goal's sub-team; false beyond MSS (the caller then rolls
  /// back what was added).
  bool joinSubteam(std::span<const RobotId> robots) {
    std::vector<RobotId>& members = subteam[current];
    for (RobotId r : robots)
      if (std::find(members.begin(), members.end(), r) == members.end()) members.push_back(r);
    return members.size() <= static_cast<std::size_t>(limits.maxSubteam);
  }

  /// The feeds `forEachGroup` offers, in the order they are tried (see FeedQueue), in a queue
  /// of the pool that stays taken until `releaseQueue` (queues nest as build recurses).
  template <class ForEachGroup>
  detail::FeedQueue& rank(ForEachGroup&& forEachGroup) {
    if (queuesTaken == queues.size()) queues.emplace_back();
    detail::FeedQueue& queue = queues[queuesTaken++];
    queue.clear();
    forEachGroup([&](std::uint32_t conn, std::uint32_t node, std::uint8_t budget, const Partners& partners) {
      const double nodeBound = genomeBound(node, budget);
      // A group that can never be fed and has no instance yet offers nothing: at A-100,
      // every robot's ps4 at budget 0 with ~95 partners.
      if (nodeBound == kInf && builtOfNode[node] == 0) return;
      partners.forEach([&](RobotId p) {
        const State s{node, p, budget};
        if (builtOfNode[node] != 0 && grown.find(instanceKey(s)).has_value())
          queue.addExisting({conn, s});
        else
          queue.addPending({conn, s}, nodeBound < kInf ? std::max(tables.lowerBound(s), nodeBound) : kInf);
        return true;
      });
    });
    return queue;
  }
  void releaseQueue() { --queuesTaken; }

  /// The next feed of `queue` to try, or none.
  std::optional<detail::Feed> nextFeed(detail::FeedQueue& queue) {
    return queue.next([&](const State& s) { return evalState(s).cost; });
  }

  /// Creates (or reuses) the instance of `s` with all its inputs fed; on failure the
  /// caller rolls back to its checkpoint.
  std::optional<std::uint32_t> build(const State& s) {
    if (++buildSteps > kMaxBuildSteps) return std::nullopt;
    const std::uint64_t key = instanceKey(s);
    if (const auto existing = grown.find(key)) {
      if (!joinSubteam(grown.upstream(*existing))) return std::nullopt;
      return existing;
    }
    if (std::find(building.begin(), building.end(), key) != building.end()) return std::nullopt;  // a cycle
    building.push_back(key);
    const GenomeNode& g = space.node(s.node);
    // (instance, type) per input, on a stack the nested builds share: each leaves it as it found it.
    const std::size_t fedBase = fedStack.size();
    struct Restore {
      std::vector<std::pair<std::uint32_t, TypeId>>& stack;
      std::size_t size;
      ~Restore() { stack.resize(size); }
    } restore{fedStack, fedBase};
    bool ok = true;
    const auto feedFrom = [&](detail::FeedQueue& candidates, TypeId type, bool link) {
      const auto release = [&](bool fedIt) {
        releaseQueue();
        return fedIt;
      };
      while (const auto c = nextFeed(candidates)) {
        const Checkpoint cp = mark();
        const auto inst = build(c->state);
        if (inst && (!link || grown.links().allow(robotOf(c->state.node), g.robot))) {
          fedStack.emplace_back(*inst, type);
          return release(true);
        }
        rollback(cp);
      }
      return release(false);
    };
    if (g.role == Role::Receive) {
      ok = s.budget > 0 &&
           feedFrom(rank([&](auto&& each) { linkFeedGroups(s, each); }), team.schema(g.schema).send, true);
    } else {
      const auto inputs = inputsOf(s.node);
      for (std::size_t slot = 0; slot < inputs.size() && ok; ++slot) {
        const TypeId type = inputs[slot];
        const RobotId subject = isOther(type) ? s.partner : g.robot;
        ok = feedFrom(rank([&](auto&& f) { forEachLocalFeedGroup(s.node, type, subject, s.budget, f); }), type, false);
      }
    }
    building.pop_back();
    if (!ok) return std::nullopt;

    const auto index = grown.add(key, {g.robot, g.schema, g.role, space.isRelational(s.node) ? s.partner : kNoId},
                                 std::span(fedStack).subspan(fedBase));
    builtNodes.push_back(s.node);
    ++builtOfNode[s.node];
    if (!joinSubteam(grown.upstream(index))) return std::nullopt;
    return index;
  }

  /// Forgets the last genome's derivations and reads `g`'s links.
  void begin(const Genome& g, const std::function<bool()>* stop) {
    genome = &g;
    stop_ = stop;
    stopped_ = false;
    stateMemo.clear();
    demandMemo.clear();
    genomeBound.begin(g);
    evaluations = 0;
    inProgress.clear();
    runTop = 0;
    queuesTaken = 0;
    senders.read(g);
  }

  std::vector<double> derivationCosts(const Genome& g, const std::vector<State>& states) {
    begin(g, nullptr);
    std::vector<double> out;
    for (const State& s : states) out.push_back(evalState(s).cost);
    genome = nullptr;
    return out;
  }

  PrunedSolution run(const Genome& g, const std::function<bool()>& stop) {
    begin(g, stop ? &stop : nullptr);
    const std::size_t n = team.robotCount();
    grown.reset(n, limits.maxHelp);
    builtNodes.clear();
    builtOfNode.assign(space.nodeCount(), 0);
    building.clear();
    subteam.assign(n, {});

    const auto& required = space.problem().task.required;
    std::vector<char> served(n * required.size(), 0);
    PrunedSolution out;
    const int passes = limits.maxSubteam > 1 ? 2 : 1;
    for (int pass = 0; pass < passes && !out.cut && !stopped_; ++pass) {
      const auto budget = static_cast<std::uint8_t>(pass == 0 ? 0 : std::min(limits.maxSubteam - 1, 255));
      for (RobotId r = 0; r < n; ++r) {
        // Between robots the solution is valid: a cut keeps the robots served so far.
        if (stopped_ || (stop && stop())) {
          out.cut = true;
          break;
        }
        current = r;
        const std::uint32_t goal = space.goalNode(r);
        for (std::size_t slot = 0; slot < required.size(); ++slot) {
          if (served[r * required.size() + slot]) continue;
          const TypeId type = required[slot];
          const RobotId subject = isOther(type) ? kAny : r;
          detail::FeedQueue& candidates =
              rank([&](auto&& each) { forEachLocalFeedGroup(goal, type, subject, budget, each); });
          while (const auto c = nextFeed(candidates)) {
            const Checkpoint cp = mark();
            buildSteps = 0;
            if (const auto inst = build(c->state)) {
              grown.connectGoal(*inst, r, type);
              served[r * required.size() + slot] = 1;
              ++out.fulfilledTypes;
              break;
            }
            rollback(cp);
          }
          releaseQueue();
        }
      }
    }
    out.cut = out.cut || stopped_;
    stop_ = nullptr;
    out.solution = grown.take();
    out.figures = computeFigures(space.problem(), out.solution);
    return out;
  }
};

Pruner::Pruner(const GenomeSpace& space, TeamLimits limits) : impl_(std::make_unique<Impl>(space, limits)) {}
Pruner::~Pruner() = default;
Pruner::Pruner(Pruner&&) noexcept = default;
Pruner& Pruner::operator=(Pruner&&) noexcept = default;

namespace {
void requireGenomeOf(const GenomeSpace& space, const Genome& genome) {
  if (genome.size() != space.connectionCount())
    throw std::invalid_argument("pruning: a genome of " + std::to_string(genome.size()) +
                                " connections for a genome space of " + std::to_string(space.connectionCount()));
}
}  // namespace

PrunedSolution Pruner::prune(const Genome& genome, const std::function<bool()>& stop) {
  requireGenomeOf(impl_->space, genome);
  return impl_->run(genome, stop);
}

std::vector<double> Pruner::derivationCosts(const Genome& genome, const std::vector<DerivationQuery>& queries) {
  const GenomeSpace& space = impl_->space;
  requireGenomeOf(space, genome);
  std::vector<detail::State> states;
  for (const DerivationQuery& q : queries) {
    if (q.node >= space.schemaNodeCount()) throw std::out_of_range("derivationCosts: not a schema node");
    if (q.budget < 0 || q.budget > 255) throw std::out_of_range("derivationCosts: budget must be in [0, 255]");
    RobotId partner = q.partner;
    if (!space.isRelational(q.node))
      partner = kNoId;
    else if (partner >= space.problem().team.robotCount())
      throw std::out_of_range("derivationCosts: a relational node needs a partner in the team");
    states.push_back({q.node, partner, static_cast<std::uint8_t>(q.budget)});
  }
  return impl_->derivationCosts(genome, states);
}

}  // namespace sbcorla
