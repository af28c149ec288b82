#include "sbcorla/evolve/pruning.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <limits>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "eval_memo.hpp"
#include "sbcorla/model/growing_solution.hpp"
#include "sbcorla/model/task.hpp"

namespace sbcorla {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr RobotId kAny = kNoId - 1;                   // a goal's `other` input: any robot but its own
constexpr std::uint64_t kMaxEvaluations = 4'000'000;  // per individual; beyond it, nothing new is derivable
constexpr std::uint32_t kMaxBuildSteps = 4'000;       // per goal type, bounds backtracking in build()

/// An instance to derive: genome node, partner (kNoId when not relational), links allowed
/// on any path below it.
struct State {
  std::uint32_t node;
  RobotId partner;
  std::uint8_t budget;
};

std::uint64_t partnerCode(RobotId p) { return p == kNoId ? 0xFFFFFFu : p; }
std::uint64_t instanceKey(const State& s) { return (std::uint64_t{s.node} << 24) | partnerCode(s.partner); }
std::uint64_t stateKey(const State& s) { return (instanceKey(s) << 8) | s.budget; }
std::uint64_t demandKey(std::uint32_t consumer, std::size_t slot, std::uint8_t budget) {
  return (std::uint64_t{consumer} << 16) | (std::uint64_t{static_cast<std::uint8_t>(slot)} << 8) | budget;
}

using detail::Deps;
using detail::Eval;

struct Candidate {
  std::uint32_t connection;
  State state;
  double cost;
  bool exists;
  std::uint32_t order;
};

}  // namespace

struct Pruner::Impl {
  const GenomeSpace& space;
  const Team& team;
  TeamLimits limits;
  const Genome* genome = nullptr;

  // Derivation costs, memoised; an item (robot, type, subject) is never derived from itself.
  detail::EvalMemo stateMemo, demandMemo;
  std::size_t budgets = 1;                  // dense memo indices: link budgets per key
  std::vector<std::size_t> stateBase;       // per node: its first state index
  std::vector<std::uint32_t> partnerCodes;  // per node: partner codes it has (1 + robots if relational)
  std::vector<std::size_t> demandBase;      // per node: its first demand index
  std::vector<std::uint64_t> inProgress;    // items being derived (a short stack)
  std::uint64_t evaluations = 0;
  std::vector<std::vector<RobotId>> senders;  // robots with a present link into each robot

  // The solution under construction and what rollback needs.
  GrowingSolution<std::uint64_t> grown;
  std::unordered_set<std::uint64_t> building;  // instances on the build stack
  std::vector<std::vector<RobotId>> subteam;   // MSS: robots feeding each goal
  RobotId current = kNoId;                     // robot whose goal is being served
  std::uint32_t buildSteps = 0;

  // Cheapest derivation of each node with every connection present and subjects ignored,
  // per link budget: a lower bound for any individual, used to skip feeds that cannot win.
  std::vector<std::vector<double>> bound;         // [budget][node]
  std::vector<std::pair<double, State>> scratch;  // candidate stack shared by nested calls

  Impl(const GenomeSpace& s, TeamLimits l) : space(s), team(s.problem().team), limits(l) {
    computeBounds();
    indexMemos();
  }

  /// Dense memo indices: per node, (budget, partner code) for states and (input, budget)
  /// for demands; a node's partners are visited in turn, so they are adjacent. Budgets never exceed MSS - 1 (<
  /// bound.size()); a team too large for the dense state table keeps every state in the hash map.
  void indexMemos() {
    constexpr std::size_t kMaxDenseStates = std::size_t{1} << 21;
    budgets = bound.size();
    const std::size_t nodes = space.nodeCount();
    stateBase.assign(nodes + 1, 0);
    partnerCodes.assign(nodes, 1);
    demandBase.assign(nodes + 1, 0);
    for (std::uint32_t node = 0; node < nodes; ++node) {
      if (space.isRelational(node)) partnerCodes[node] = static_cast<std::uint32_t>(team.robotCount() + 1);
      stateBase[node + 1] = stateBase[node] + partnerCodes[node] * budgets;
      demandBase[node + 1] = demandBase[node] + space.inputsOf(node).size() * budgets;
    }
    if (stateBase[nodes] > kMaxDenseStates) partnerCodes.assign(nodes, 0);  // all hashed
    stateMemo.resize(stateBase[nodes] > kMaxDenseStates ? 0 : stateBase[nodes]);
    demandMemo.resize(demandBase[nodes]);
  }

  [[nodiscard]] std::size_t stateIndex(const State& s) const {
    const std::size_t code = s.partner == kNoId ? 0 : std::size_t{s.partner} + 1;
    if (code >= partnerCodes[s.node] || s.budget >= budgets) return detail::EvalMemo::kNoIndex;
    return stateBase[s.node] + std::size_t{s.budget} * partnerCodes[s.node] + code;
  }

  [[nodiscard]] std::size_t demandIndex(std::uint32_t consumer, std::size_t slot, std::uint8_t budget) const {
    // demandKey keeps 8 bits of the slot; beyond them the keyed map answers as it did.
    if (slot > 0xFF || budget >= budgets) return detail::EvalMemo::kNoIndex;
    return demandBase[consumer] + slot * budgets + budget;
  }

  void computeBounds() {
    const int budgets = std::clamp(limits.maxSubteam, 1, 256);
    bound.assign(static_cast<std::size_t>(budgets), std::vector<double>(space.nodeCount(), kInf));
    for (int b = 0; b < budgets; ++b) {
      auto& lb = bound[static_cast<std::size_t>(b)];
      for (bool changed = true; changed;) {  // costs are >= 0: converges
        changed = false;
        for (std::uint32_t node = 0; node < space.schemaNodeCount(); ++node) {
          double total = space.standaloneCost(node);
          if (space.node(node).role == Role::Receive) {
            double best = kInf;
            if (b > 0)
              for (std::uint32_t c : space.incoming(node))
                best = std::min(best, bound[static_cast<std::size_t>(b - 1)][space.connection(c).from]);
            total += best;
          } else {
            const auto in = space.incoming(node);
            for (TypeId type : space.inputsOf(node)) {
              double best = kInf;
              for (std::uint32_t c : in)
                if (space.connection(c).type == type) best = std::min(best, lb[space.connection(c).from]);
              total += best;
            }
          }
          if (total < lb[node]) {
            lb[node] = total;
            changed = true;
          }
        }
      }
    }
  }

  [[nodiscard]] double lowerBound(const State& s) const {
    return bound[std::min<std::size_t>(s.budget, bound.size() - 1)][s.node];
  }

  /// The cheapest of the candidates `forEach` offers, visited by ascending lower bound and
  /// stopping at the first whose bound cannot beat the best found.
  template <class ForEach>
  Eval cheapest(ForEach&& forEach) {
    const std::size_t base = scratch.size();
    forEach([&](std::uint32_t, const State& st) {
      const double lb = lowerBound(st);
      if (lb < kInf) scratch.emplace_back(lb, st);
    });
    std::stable_sort(scratch.begin() + static_cast<std::ptrdiff_t>(base), scratch.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Eval best{kInf, {}};
    for (std::size_t i = base; i < scratch.size(); ++i) {
      if (scratch[i].first >= best.cost) break;
      const State st = scratch[i].second;  // evalState may grow (reallocate) the stack
      takeMin(best, evalState(st));
    }
    scratch.resize(base);
    return best;
  }

  [[nodiscard]] RobotId robotOf(std::uint32_t node) const { return space.node(node).robot; }

  // ---- candidates ------------------------------------------------------------------

  /// Feeds of input `type` of `consumer` whose output is about `subject` (kAny: any robot
  /// but the consumer's).
  template <class F>
  void forEachLocalFeed(std::uint32_t consumer, TypeId type, RobotId subject, std::uint8_t budget, F&& f) const {
    const RobotId r = robotOf(consumer);
    const bool other = team.isOther(type);
    for (std::uint32_t c : space.incoming(consumer)) {
      const Connection& conn = space.connection(c);
      if (conn.type != type || !genome->has(c)) continue;
      if (!space.isRelational(conn.from)) {
        f(c, State{conn.from, kNoId, budget});
      } else if (other && subject != kAny) {
        f(c, State{conn.from, subject, budget});
      } else {
        // The partner is free: a node whose output is its own robot's takes a robot that
        // links to it; a goal asking for information about "another robot" likewise, or
        // any robot when none links to it.
        const auto& from = senders[r];
        if (!from.empty() || !space.node(consumer).isGoal()) {
          for (RobotId p : from) f(c, State{conn.from, p, budget});
        } else {
          for (RobotId p = 0; p < team.robotCount(); ++p)
            if (p != r) f(c, State{conn.from, p, budget});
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
    const bool sendOther = team.isOther(schema.send);
    const auto below = static_cast<std::uint8_t>(s.budget - 1);
    if (!team.isOther(schema.receive)) {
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

  // ---- derivation costs ------------------------------------------------------------

  /// The information a state produces: its robot, output type and subject; what a send
  /// node transmits is a separate item from what its robot holds.
  [[nodiscard]] std::uint64_t itemOf(const State& s) const {
    const GenomeNode& g = space.node(s.node);
    const Schema& schema = team.schema(g.schema);
    const TypeId type = g.role == Role::Send ? schema.send : space.outputOf(s.node);
    const RobotId subject = team.isOther(type) ? s.partner : g.robot;
    const std::uint64_t n = team.robotCount();
    const std::uint64_t types = team.infoTypes().size();
    return (((std::uint64_t{g.robot} * types + type) * n + subject) << 1) | (g.role == Role::Send ? 1u : 0u);
  }

  [[nodiscard]] bool deriving(std::uint64_t item) const {
    return std::find(inProgress.begin(), inProgress.end(), item) != inProgress.end();
  }

  [[nodiscard]] bool valid(const Eval& e) const {
    if (e.deps.overflow) return false;
    for (std::uint8_t i = 0; i < e.deps.count; ++i)
      if (!deriving(e.deps.items[i])) return false;
    return true;
  }

  template <class Compute>
  Eval memoised(detail::EvalMemo& memo, std::size_t index, std::uint64_t key, Compute&& compute) {
    if (const auto e = memo.find(index, key); e && valid(*e)) return *e;
    if (++evaluations > kMaxEvaluations) {
      Eval none{kInf, {}};
      none.deps.overflow = true;
      return none;
    }
    Eval result = compute();
    if (!result.deps.overflow) memo.put(index, key, result);
    return result;
  }

  static void takeMin(Eval& best, const Eval& e) {
    best.cost = std::min(best.cost, e.cost);
    best.deps.merge(e.deps);
  }

  Eval feeds(std::uint32_t consumer, TypeId type, RobotId subject, std::uint8_t budget) {
    return cheapest([&](auto&& f) { forEachLocalFeed(consumer, type, subject, budget, f); });
  }

  /// Inputs about the consumer's own robot (and goal inputs) do not depend on the
  /// consumer's partner: memoised per (consumer, input, budget).
  Eval demand(std::uint32_t consumer, std::size_t slot, std::uint8_t budget) {
    return memoised(demandMemo, demandIndex(consumer, slot, budget), demandKey(consumer, slot, budget), [&] {
      const TypeId type = space.inputsOf(consumer)[slot];
      const RobotId subject = team.isOther(type) ? kAny : robotOf(consumer);
      return feeds(consumer, type, subject, budget);
    });
  }

  Eval evalState(const State& s) {
    const std::uint64_t item = itemOf(s);
    if (deriving(item)) {
      Eval cut{kInf, {}};
      cut.deps.add(item);
      return cut;
    }
    return memoised(stateMemo, stateIndex(s), stateKey(s), [&] {
      inProgress.push_back(item);
      Eval total{space.standaloneCost(s.node), {}};
      const auto add = [&](const Eval& e) {
        total.cost += e.cost;
        total.deps.merge(e.deps);
      };
      if (space.node(s.node).role == Role::Receive) {
        if (s.budget == 0) {
          total.cost = kInf;
        } else {
          add(cheapest([&](auto&& f) { forEachLinkFeed(s, f); }));
        }
      } else {
        const auto inputs = space.inputsOf(s.node);
        for (std::size_t slot = 0; slot < inputs.size() && total.cost < kInf; ++slot)
          add(team.isOther(inputs[slot]) ? feeds(s.node, inputs[slot], s.partner, s.budget)
                                         : demand(s.node, slot, s.budget));
      }
      inProgress.pop_back();
      total.deps.remove(item);
      return total;
    });
  }

  // ---- building the solution -------------------------------------------------------

  struct Checkpoint {
    GrowingSolution<std::uint64_t>::Checkpoint grown;
    std::vector<RobotId> subteam;
  };

  Checkpoint mark() const { return {grown.mark(), subteam[current]}; }

  void rollback(const Checkpoint& cp) {
    grown.rollback(cp.grown);
    subteam[current] = cp.subteam;
  }

  bool joinSubteam(const std::vector<RobotId>& robots) {
    std::vector<RobotId> merged = robotUnion(subteam[current], robots);
    if (merged.size() > static_cast<std::size_t>(limits.maxSubteam)) return false;
    subteam[current] = std::move(merged);
    return true;
  }

  /// Ranks feeds: existing instances first (they cost nothing more), then by derivation
  /// cost, then in connection order.
  template <class ForEach>
  std::vector<Candidate> rank(ForEach&& forEach) {
    std::vector<Candidate> out;
    forEach([&](std::uint32_t conn, const State& s) {
      const bool exists = grown.find(instanceKey(s)).has_value();
      const double cost = exists ? 0.0 : evalState(s).cost;
      if (exists || cost < kInf) out.push_back({conn, s, cost, exists, static_cast<std::uint32_t>(out.size())});
    });
    std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
      if (a.exists != b.exists) return a.exists;
      if (a.cost != b.cost) return a.cost < b.cost;
      return a.order < b.order;
    });
    return out;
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
    if (!building.insert(key).second) return std::nullopt;  // would close a cycle
    const GenomeNode& g = space.node(s.node);
    std::vector<std::pair<std::uint32_t, TypeId>> fed;  // (instance, type) per input
    bool ok = true;
    const auto feedFrom = [&](const std::vector<Candidate>& candidates, TypeId type, bool link) {
      for (const Candidate& c : candidates) {
        const Checkpoint cp = mark();
        const auto inst = build(c.state);
        if (inst && (!link || grown.links().allow(robotOf(c.state.node), g.robot))) {
          fed.emplace_back(*inst, type);
          return true;
        }
        rollback(cp);
      }
      return false;
    };
    if (g.role == Role::Receive) {
      ok = s.budget > 0 && feedFrom(rank([&](auto&& f) { forEachLinkFeed(s, f); }), team.schema(g.schema).send, true);
    } else {
      const auto inputs = space.inputsOf(s.node);
      for (std::size_t slot = 0; slot < inputs.size() && ok; ++slot) {
        const TypeId type = inputs[slot];
        const RobotId subject = team.isOther(type) ? s.partner : g.robot;
        ok = feedFrom(rank([&](auto&& f) { forEachLocalFeed(s.node, type, subject, s.budget, f); }), type, false);
      }
    }
    building.erase(key);
    if (!ok) return std::nullopt;

    const auto index = grown.add(key, {g.robot, g.schema, g.role, space.isRelational(s.node) ? s.partner : kNoId}, fed);
    if (!joinSubteam(grown.upstream(index))) return std::nullopt;
    return index;
  }

  PrunedSolution run(const Genome& g) {
    genome = &g;
    const std::size_t n = team.robotCount();
    stateMemo.clear();
    demandMemo.clear();
    evaluations = 0;
    inProgress.clear();
    scratch.clear();
    senders.assign(n, {});
    for (std::uint32_t c = space.linkBegin(); c < space.connectionCount(); ++c)
      if (g.has(c)) senders[robotOf(space.connection(c).to)].push_back(robotOf(space.connection(c).from));
    for (auto& list : senders) list.erase(std::unique(list.begin(), list.end()), list.end());  // links run by sender

    grown.reset(n, limits.maxHelp);
    building.clear();
    subteam.assign(n, {});

    const auto& required = space.problem().task.required;
    std::vector<char> served(n * required.size(), 0);
    PrunedSolution out;
    const int passes = limits.maxSubteam > 1 ? 2 : 1;
    for (int pass = 0; pass < passes; ++pass) {
      const auto budget = static_cast<std::uint8_t>(pass == 0 ? 0 : std::min(limits.maxSubteam - 1, 255));
      for (RobotId r = 0; r < n; ++r) {
        current = r;
        const std::uint32_t goal = space.goalNode(r);
        for (std::size_t slot = 0; slot < required.size(); ++slot) {
          if (served[r * required.size() + slot]) continue;
          const TypeId type = required[slot];
          const RobotId subject = team.isOther(type) ? kAny : r;
          for (const Candidate& c : rank([&](auto&& f) { forEachLocalFeed(goal, type, subject, budget, f); })) {
            const Checkpoint cp = mark();
            buildSteps = 0;
            if (const auto inst = build(c.state)) {
              grown.connectGoal(*inst, r, type);
              served[r * required.size() + slot] = 1;
              ++out.fulfilledTypes;
              break;
            }
            rollback(cp);
          }
        }
      }
    }
    out.solution = grown.take();
    out.figures = computeFigures(space.problem(), out.solution);
    return out;
  }
};

Pruner::Pruner(const GenomeSpace& space, TeamLimits limits) : impl_(std::make_unique<Impl>(space, limits)) {}
Pruner::~Pruner() = default;
Pruner::Pruner(Pruner&&) noexcept = default;
Pruner& Pruner::operator=(Pruner&&) noexcept = default;

PrunedSolution Pruner::prune(const Genome& genome) { return impl_->run(genome); }

}  // namespace sbcorla
