#include "pruning_tables.hpp"

#include <algorithm>

#include "sbcorla/model/team.hpp"

namespace sbcorla::detail {

namespace {
// Dense state entries per pruner (16 bytes each); larger teams use the keyed map.
constexpr std::size_t kMaxDenseStates = std::size_t{1} << 21;
}  // namespace

PruningTables::PruningTables(const GenomeSpace& space, TeamLimits limits) {
  const Team& team = space.problem().team;
  const std::size_t nodes = space.nodeCount();
  for (std::uint32_t node = 0; node < nodes; ++node) inputs_.push_back(space.inputsOf(node));
  for (TypeId t = 0; t < team.infoTypes().size(); ++t) otherType_.push_back(team.isOther(t) ? 1 : 0);
  computeBounds(space, limits);

  // An item is (robot, type, subject, sent?), numbered ((robot * types + type) * n + subject) * 2 + sent.
  const std::uint64_t n = team.robotCount();
  const std::uint64_t types = team.infoTypes().size();
  robot_.assign(nodes, kNoId);
  itemBase_.assign(nodes, 0);
  itemSend_.assign(nodes, 0);
  itemAboutPartner_.assign(nodes, 0);
  for (std::uint32_t node = 0; node < space.schemaNodeCount(); ++node) {
    const GenomeNode& g = space.node(node);
    const TypeId type = g.role == Role::Send ? team.schema(g.schema).send : space.outputOf(node);
    robot_[node] = g.robot;
    itemBase_[node] = (std::uint64_t{g.robot} * types + type) * n;
    itemSend_[node] = g.role == Role::Send ? 1 : 0;
    itemAboutPartner_[node] = isOther(type) ? 1 : 0;
  }

  budgets_ = bound_.size();  // budgets never exceed MSS - 1 < bound_.size()
  stateBase_.assign(nodes + 1, 0);
  partnerCodes_.assign(nodes, 1);
  demandBase_.assign(nodes + 1, 0);
  for (std::uint32_t node = 0; node < nodes; ++node) {
    if (space.isRelational(node)) partnerCodes_[node] = static_cast<std::uint32_t>(n + 1);
    stateBase_[node + 1] = stateBase_[node] + partnerCodes_[node] * budgets_;
    demandBase_[node + 1] = demandBase_[node] + inputs_[node].size() * budgets_;
  }
  stateSlots_ = stateBase_[nodes];
  if (stateSlots_ > kMaxDenseStates) {
    partnerCodes_.assign(nodes, 0);  // no state has a dense index
    stateSlots_ = 0;
  }
  stateBound_.assign(stateSlots_, kInf);
  consumerBase_.assign(nodes, EvalMemo::kNoIndex);
  for (std::uint32_t node = 0; node < nodes && stateSlots_ > 0; ++node) {
    // A send whose receive makes the receiver's own information: its partner is the
    // receiver, whose item is in progress wherever the send is derived for it.
    const GenomeNode& g = space.node(node);
    TypeId receiverItem = kNoId;
    if (g.role == Role::Send && !isOther(team.schema(g.schema).receive)) receiverItem = team.schema(g.schema).receive;
    if (receiverItem != kNoId) {
      consumerBase_[node] = consumerBound_.size();
      consumerBound_.resize(consumerBound_.size() + stateBase_[node + 1] - stateBase_[node], kInf);
    }
    for (std::uint32_t code = 0; code < partnerCodes_[node]; ++code)
      for (std::size_t b = 0; b < budgets_; ++b) {
        const State s{node, code == 0 ? kNoId : code - 1, static_cast<std::uint8_t>(b)};
        const std::size_t i = stateIndex(s);
        stateBound_[i] = stateBound(space, s, 2, {});
        if (receiverItem != kNoId)
          consumerBound_[consumerBase_[node] + i - stateBase_[node]] =
              std::max(stateBound_[i], stateBound(space, s, 2, {s.partner, receiverItem}));
      }
  }
}

// What evalState would add up for `s` with every connection present, subjects followed
// where the partner fixes them, the node bounds below `depth` levels.
double PruningTables::stateBound(const GenomeSpace& space, const State& s, int depth, Forbidden forbidden) const {
  const Team& team = space.problem().team;
  const GenomeNode& g = space.node(s.node);
  if (g.robot == forbidden.robot && forbidden.robot != kNoId) {
    // The forbidden item is its robot's own information: made here, or sent from here.
    const TypeId made = g.role == Role::Send ? team.schema(g.schema).send : space.outputOf(s.node);
    if (made == forbidden.type) return kInf;
  }
  const double own = lowerBound(s.node, s.budget);
  if (depth == 0 || own == kInf || !space.isRelational(s.node) || s.partner == kNoId) return own;
  double total = space.standaloneCost(s.node);
  if (g.role == Role::Receive) {
    const Schema& schema = team.schema(g.schema);
    if (s.budget == 0) return kInf;
    if (!isOther(schema.receive) || isOther(schema.send)) return own;  // any of several senders
    // The partner's own information: only the partner's send can feed it.
    const std::uint32_t send = space.find(s.partner, g.schema, Role::Send);
    if (send == kNoId || space.findConnection(send, s.node) == kNoId) return kInf;
    total += stateBound(space, State{send, kNoId, static_cast<std::uint8_t>(s.budget - 1)}, depth - 1, forbidden);
  } else {
    const auto in = space.incoming(s.node);
    for (TypeId type : inputsOf(s.node)) {
      double best = kInf;
      for (std::uint32_t c : in) {
        const Connection& conn = space.connection(c);
        if (conn.type != type) continue;
        // An input about the partner fixes the feeding node's partner; others leave it free.
        const bool followed = isOther(type) && space.isRelational(conn.from);
        best = std::min(best, followed ? stateBound(space, State{conn.from, s.partner, s.budget}, depth - 1, forbidden)
                                       : lowerBound(conn.from, s.budget));
      }
      total += best;
    }
  }
  return std::max(own, total);
}

void PruningTables::computeBounds(const GenomeSpace& space, TeamLimits limits) {
  const int budgets = std::clamp(limits.maxSubteam, 1, 256);
  bound_.assign(static_cast<std::size_t>(budgets), std::vector<double>(space.nodeCount(), kInf));
  feedBound_.assign(static_cast<std::size_t>(budgets), std::vector<double>(space.linkBegin(), 0.0));
  for (int b = 0; b < budgets; ++b) {
    auto& lb = bound_[static_cast<std::size_t>(b)];
    const std::vector<double>* below = b > 0 ? &bound_[static_cast<std::size_t>(b - 1)] : nullptr;
    std::vector<double>& feed = feedBound_[static_cast<std::size_t>(b)];
    const std::vector<double> floor = ownItemBounds(space, below, feed);
    for (bool changed = true; changed;) {  // costs are >= 0: converges
      changed = false;
      for (std::uint32_t node = 0; node < space.schemaNodeCount(); ++node) {
        const double total = std::max(floor[node], relaxed(space, node, lb, below));
        if (total < lb[node]) {
          lb[node] = total;
          changed = true;
        }
      }
    }
    for (std::uint32_t c = 0; c < space.linkBegin(); ++c) feed[c] = std::max(feed[c], lb[space.connection(c).from]);
  }
}

// Standalone cost plus the cheapest feed of each input under `values` (receive nodes:
// the cheapest send one link down, under `below`; none at budget 0).
double PruningTables::relaxed(const GenomeSpace& space, std::uint32_t node, const std::vector<double>& values,
                              const std::vector<double>* below) const {
  double total = space.standaloneCost(node);
  if (space.node(node).role == Role::Receive) {
    double best = kInf;
    if (below)
      for (std::uint32_t c : space.incoming(node)) best = std::min(best, (*below)[space.connection(c).from]);
    return total + best;
  }
  const auto in = space.incoming(node);
  for (TypeId type : inputsOf(node)) {
    double best = kInf;
    for (std::uint32_t c : in)
      if (space.connection(c).type == type) best = std::min(best, values[space.connection(c).from]);
    total += best;
  }
  return total;
}

// A node whose output is its robot's own information may not use that information below
// it (no item from itself): its bound with every producer of it on the robot removed.
// Other robots' parts keep their ordinary bounds, so this stays a lower bound.
// `restrictedFeed` gets, for each local connection into such a node, its source's bound
// under the same restriction.
std::vector<double> PruningTables::ownItemBounds(const GenomeSpace& space, const std::vector<double>* below,
                                                 std::vector<double>& restrictedFeed) const {
  std::vector<double> out(space.nodeCount(), 0.0);
  std::vector<double> local(space.nodeCount(), kInf);
  const std::size_t robots = space.problem().team.robotCount();
  for (RobotId r = 0; r < robots; ++r) {
    const auto [first, last] = space.nodesOf(r);
    for (std::uint32_t n = first; n < last; ++n) {
      const TypeId item = space.outputOf(n);
      if (item == kNoId || isOther(item)) continue;
      bool seen = false;  // one restricted fixpoint per (robot, type), at its first producer
      for (std::uint32_t m = first; m < n && !seen; ++m) seen = space.outputOf(m) == item;
      if (seen) continue;
      for (std::uint32_t m = first; m < last; ++m) local[m] = kInf;
      for (bool changed = true; changed;) {
        changed = false;
        for (std::uint32_t m = first; m < last; ++m) {
          if (space.outputOf(m) == item) continue;  // a producer of the item: never below it
          const double v = relaxed(space, m, local, below);
          if (v < local[m]) {
            local[m] = v;
            changed = true;
          }
        }
      }
      for (std::uint32_t m = n; m < last; ++m) {
        if (space.outputOf(m) != item) continue;
        out[m] = relaxed(space, m, local, below);
        for (std::uint32_t c : space.incoming(m))
          if (c < space.linkBegin()) restrictedFeed[c] = local[space.connection(c).from];
      }
    }
  }
  return out;
}

}  // namespace sbcorla::detail
