#include "support/random_problem.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include <fmt/format.h>

namespace sbcorla::test {

Problem randomProblem(Rng& rng, const RandomProblemOptions& o) {
  Team team;
  const int nSensors = static_cast<int>(rng.between(2, 4));
  std::vector<SensorId> sensors;
  for (int i = 0; i < nSensors; ++i)
    sensors.push_back(team.addSensor({fmt::format("s{}", i), static_cast<double>(rng.between(0, 3))}));
  const SensorId comm = team.addSensor({"comm", 0.0});
  const int nTypes = static_cast<int>(rng.between(o.minTypes, o.maxTypes));
  std::vector<TypeId> types;
  for (int i = 0; i < nTypes; ++i) {
    const bool other = i == 1 || (i > 1 && rng.chance(0.4));
    types.push_back(team.addInfoType({fmt::format("f{}", i), other ? Subject::Other : Subject::Self, ""}));
  }
  int k = 0;
  auto cost = [&] { return 0.5 * static_cast<double>(rng.between(1, 4)); };
  auto success = [&] { return 0.9 + 0.01 * static_cast<double>(rng.between(0, 10)); };
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng.below(n)); };
  // Producers needing one sensor and no input, at least one per type.
  for (TypeId t : types) {
    const int producers = static_cast<int>(rng.between(1, 2));
    for (int j = 0; j < producers; ++j)
      team.addSchema({fmt::format("p{}", k++),
                      SchemaKind::Perceptual,
                      {sensors[pick(sensors.size())]},
                      {},
                      t,
                      kNoId,
                      kNoId,
                      cost(),
                      success()});
  }
  // Computations with 1-2 inputs.
  const int computations = static_cast<int>(rng.between(2, 5));
  for (int j = 0; j < computations; ++j) {
    Schema s{fmt::format("c{}", k++),
             SchemaKind::Perceptual,
             {},
             {},
             types[pick(types.size())],
             kNoId,
             kNoId,
             cost(),
             success()};
    const int inputs = static_cast<int>(rng.between(1, 2));
    for (int i = 0; i < inputs; ++i) {
      const TypeId t = types[pick(types.size())];
      if (std::find(s.inputs.begin(), s.inputs.end(), t) == s.inputs.end()) s.inputs.push_back(t);
    }
    if (rng.chance(0.3)) s.sensors = {sensors[pick(sensors.size())]};
    team.addSchema(std::move(s));
  }
  // Communication schemas; the first two are the spec's own/other pair on f0/f1.
  team.addSchema({"cs_own", SchemaKind::Communication, {comm}, {}, kNoId, types[0], types[1], 0.5, success()});
  team.addSchema({"cs_other", SchemaKind::Communication, {comm}, {}, kNoId, types[1], types[0], 0.5, success()});
  if (rng.chance(0.5))
    team.addSchema({"cs_x",
                    SchemaKind::Communication,
                    {comm},
                    {},
                    kNoId,
                    types[pick(types.size())],
                    types[pick(types.size())],
                    0.5,
                    success()});
  const int nRobots = static_cast<int>(rng.between(o.minRobots, o.maxRobots));
  for (int r = 0; r < nRobots; ++r) {
    std::vector<SensorId> has;
    for (SensorId s : sensors)
      if (rng.chance(0.45)) has.push_back(s);
    if (rng.chance(0.85)) has.push_back(comm);
    std::sort(has.begin(), has.end());
    team.addRobot({fmt::format("r{}", r + 1), has, "", ""});
  }
  team.setLimits({static_cast<int>(rng.between(2, 4)), static_cast<int>(rng.between(1, 3))});
  Task task{"random", {types[0]}};
  if (rng.chance(0.5)) task.required.push_back(types[static_cast<std::size_t>(rng.between(1, nTypes - 1))]);
  return Problem{std::move(team), std::move(task)};
}

namespace {

class Constructor {
 public:
  Constructor(const Problem& p, Rng& rng, int maxDepth)
      : p_(p), team_(p.team), rng_(rng), maxDepth_(maxDepth), targets_(team_.robotCount()) {}

  TeamSolution build() {
    std::vector<RobotId> order(team_.robotCount());
    for (RobotId r = 0; r < order.size(); ++r) order[r] = r;
    rng_.shuffle(order);
    for (RobotId r : order) {
      if (!rng_.chance(0.8)) continue;
      // A random sub-team containing r, of at most MSS robots.
      std::vector<RobotId> others;
      for (RobotId x = 0; x < team_.robotCount(); ++x)
        if (x != r) others.push_back(x);
      rng_.shuffle(others);
      Mask allowed = bit(r);
      const auto extra = rng_.below(static_cast<std::uint64_t>(team_.limits().maxSubteam));
      for (std::size_t i = 0; i < others.size() && i < extra; ++i) allowed |= bit(others[i]);
      for (TypeId t : p_.task.required) {
        RobotId subject = r;
        if (team_.isOther(t)) subject = others.empty() ? kNoId : others[rng_.below(others.size())];
        if (subject == kNoId) continue;
        if (auto n = produce(r, t, subject, allowed, maxDepth_))
          sol_.connect(NodeRef::instance(*n), NodeRef::goal(r), t);
      }
    }
    return std::move(sol_);
  }

 private:
  using Mask = std::uint64_t;
  using Key = std::tuple<RobotId, SchemaId, Role, RobotId>;
  static Mask bit(RobotId r) { return Mask{1} << r; }

  struct Snapshot {
    std::size_t nodes, edges;
    std::vector<std::set<RobotId>> targets;
  };
  Snapshot snapshot() const { return {sol_.nodes.size(), sol_.edges.size(), targets_}; }
  void rollback(const Snapshot& s) {
    for (std::size_t i = s.nodes; i < sol_.nodes.size(); ++i) {
      const auto& n = sol_.nodes[i];
      keys_.erase({n.robot, n.schema, n.role, n.about});
    }
    sol_.nodes.resize(s.nodes);
    ancestry_.resize(s.nodes);
    sol_.edges.resize(s.edges);
    targets_ = s.targets;
  }

  std::uint32_t create(const SchemaInstance& n, Mask ancestry) {
    const auto id = sol_.add(n);
    ancestry_.push_back(ancestry | bit(n.robot));
    keys_.emplace(Key{n.robot, n.schema, n.role, n.about}, id);
    return id;
  }

  /// An existing node for `key` usable within `allowed`, or: kNoId = absent, kBlocked = present but not usable.
  static constexpr std::uint32_t kBlocked = kNoId - 1;
  std::uint32_t existing(const Key& key, Mask allowed) const {
    auto it = keys_.find(key);
    if (it == keys_.end()) return kNoId;
    return (ancestry_[it->second] & ~allowed) == 0 ? it->second : kBlocked;
  }

  RobotId subjectOf(std::uint32_t node) const {
    const auto& n = sol_.nodes[node];
    const TypeId t = team_.outputOf(n.schema, n.role);
    return team_.isOther(t) ? n.about : n.robot;
  }

  /// A node on robot r whose output is type t about robot s, using only robots in `allowed`.
  std::optional<std::uint32_t> produce(RobotId r, TypeId t, RobotId s, Mask allowed, int depth) {
    if (depth < 0) return std::nullopt;
    // Share an existing producer now and then (outputs may feed any number of edges).
    if (rng_.chance(0.7)) {
      for (std::uint32_t i = 0; i < sol_.nodes.size(); ++i) {
        const auto& n = sol_.nodes[i];
        if (n.robot == r && team_.outputOf(n.schema, n.role) == t && subjectOf(i) == s &&
            (ancestry_[i] & ~allowed) == 0)
          return i;
      }
    }
    std::vector<SchemaId> options(team_.schemasOf(r).begin(), team_.schemasOf(r).end());
    rng_.shuffle(options);
    for (SchemaId sc : options) {
      const Schema& schema = team_.schema(sc);
      const Snapshot snap = snapshot();
      std::optional<std::uint32_t> got;
      if (!schema.isCommunication() && schema.output == t)
        got = viaSchema(r, sc, s, allowed, depth);
      else if (schema.isCommunication() && schema.receive == t)
        got = viaLink(r, sc, s, allowed, depth);
      if (got) return got;
      rollback(snap);
    }
    return std::nullopt;
  }

  std::optional<std::uint32_t> viaSchema(RobotId r, SchemaId sc, RobotId s, Mask allowed, int depth) {
    const Schema& schema = team_.schema(sc);
    const bool relational = team_.isRelational(sc, Role::None);
    RobotId partner = kNoId;
    if (team_.isOther(schema.output)) {
      partner = s;
    } else {
      if (s != r) return std::nullopt;
      if (relational) {
        std::vector<RobotId> cands;
        for (RobotId x = 0; x < team_.robotCount(); ++x)
          if (x != r) cands.push_back(x);
        if (cands.empty()) return std::nullopt;
        partner = cands[rng_.below(cands.size())];
      }
    }
    const Key key{r, sc, Role::None, partner};
    if (existing(key, allowed) != kNoId) return std::nullopt;  // the sharing step had its chance
    std::vector<std::uint32_t> feeds;
    Mask ancestry = 0;
    for (TypeId in : schema.inputs) {
      auto child = produce(r, in, team_.isOther(in) ? partner : r, allowed, depth - 1);
      if (!child) return std::nullopt;
      feeds.push_back(*child);
      ancestry |= ancestry_[*child];
    }
    if (keys_.count(key)) return std::nullopt;  // the inputs' derivation created it meanwhile
    const auto id = create({r, sc, Role::None, partner}, ancestry);
    for (std::size_t i = 0; i < feeds.size(); ++i)
      sol_.connect(NodeRef::instance(feeds[i]), NodeRef::instance(id), schema.inputs[i]);
    return id;
  }

  std::optional<std::uint32_t> viaLink(RobotId r, SchemaId sc, RobotId s, Mask allowed, int depth) {
    const Schema& c = team_.schema(sc);
    RobotId q = s;  // subject of what must be transmitted
    const RobotId receiveAbout = team_.isOther(c.receive) ? s : kNoId;
    if (!team_.isOther(c.receive) && s != r) return std::nullopt;
    if (existing({r, sc, Role::Receive, receiveAbout}, allowed) != kNoId) return std::nullopt;
    std::vector<RobotId> senders;
    for (RobotId j = 0; j < team_.robotCount(); ++j) {
      if (j == r || !(allowed & bit(j)) || !team_.hasSchema(j, sc)) continue;
      if (!team_.isOther(c.send) && j != q) continue;  // a self type is about its sender
      if (team_.isOther(c.send) && j == q) continue;   // an other type is about someone else
      std::set<RobotId> t = targets_[j];
      t.insert(r);
      if (static_cast<int>(t.size()) > team_.limits().maxHelp) continue;
      senders.push_back(j);
    }
    if (senders.empty()) return std::nullopt;
    const RobotId j = senders[rng_.below(senders.size())];
    const RobotId sendAbout = team_.isOther(c.send) ? q : kNoId;
    std::uint32_t send = existing({j, sc, Role::Send, sendAbout}, allowed);
    if (send == kBlocked) return std::nullopt;
    if (send == kNoId) {
      auto child = produce(j, c.send, q, allowed, depth - 1);
      if (!child || keys_.count({j, sc, Role::Send, sendAbout})) return std::nullopt;
      send = create({j, sc, Role::Send, sendAbout}, ancestry_[*child]);
      sol_.connect(NodeRef::instance(*child), NodeRef::instance(send), c.send);
    }
    if (keys_.count({r, sc, Role::Receive, receiveAbout})) return std::nullopt;
    std::set<RobotId> t = targets_[j];  // the sender's derivation may have used up its help
    t.insert(r);
    if (static_cast<int>(t.size()) > team_.limits().maxHelp) return std::nullopt;
    const auto recv = create({r, sc, Role::Receive, receiveAbout}, ancestry_[send]);
    sol_.connect(NodeRef::instance(send), NodeRef::instance(recv), c.send);
    targets_[j].insert(r);
    return recv;
  }

  const Problem& p_;
  const Team& team_;
  Rng& rng_;
  int maxDepth_;
  TeamSolution sol_;
  std::vector<Mask> ancestry_;
  std::map<Key, std::uint32_t> keys_;
  std::vector<std::set<RobotId>> targets_;
};

}  // namespace

TeamSolution randomValidSolution(const Problem& problem, Rng& rng, int maxDepth) {
  return Constructor(problem, rng, maxDepth).build();
}

Problem randomProblem(std::uint64_t stream, int minRobots, int maxRobots) {
  Rng rng(stream);
  RandomProblemOptions options;
  options.minRobots = minRobots;
  options.maxRobots = maxRobots;
  return randomProblem(rng, options);
}

}  // namespace sbcorla::test
