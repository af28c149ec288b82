#include "sbcorla/search/team_assembler.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "assembler_constants.hpp"

// The graph, its undo log, materialising a potential solution, and assign().

namespace sbcorla {

using detail::kInf;
using detail::kMemoEntries;

TeamAssembler::TeamAssembler(const Problem& problem)
    : team_(problem.team),
      byRobot_(problem.team.robotCount()),
      targets_(problem.team.robotCount()),
      served_(problem.team.robotCount(), false),
      sensorClass_(problem.team.robotCount()),
      aboutCount_(problem.team.robotCount(), 0),
      cheapestProducer_(problem.team.infoTypes().size(), kInf),
      robotStamp_(problem.team.robotCount(), 0),
      minSuccess_(problem.task.minSuccess),
      estimates_(problem.estimates) {
  sensorOffset_.reserve(team_.robotCount());
  std::size_t slots = 0;
  for (RobotId r = 0; r < team_.robotCount(); ++r)
    sensorOffset_.push_back(slots), slots += team_.robot(r).sensors.size();
  sensorUse_.assign(slots, 0);
  schemaHolders_.resize(team_.schemas().size());
  for (RobotId r = 0; r < team_.robotCount(); ++r)
    for (SchemaId s : team_.schemasOf(r)) schemaHolders_[s].push_back(r);
  std::map<std::vector<SensorId>, std::uint32_t> classes;
  for (RobotId r = 0; r < team_.robotCount(); ++r)
    sensorClass_[r] =
        classes.try_emplace(team_.robot(r).sensors, static_cast<std::uint32_t>(classes.size())).first->second;
  for (const Schema& s : team_.schemas())
    if (!s.isCommunication() && s.output < cheapestProducer_.size())
      cheapestProducer_[s.output] = std::min(cheapestProducer_[s.output], s.cost);
  // A robot with estimates of its own is not interchangeable with its sensor twins.
  auto next = static_cast<std::uint32_t>(classes.size());
  RobotId last = kNoId;
  for (const auto& [key, p] : estimates_.overrides())
    if (key.first != last && key.first < sensorClass_.size()) sensorClass_[last = key.first] = next++;
}

std::size_t TeamAssembler::usedSensorSlot(RobotId robot, SensorId sensor) const {
  const std::size_t slot = sensorSlot(robot, sensor);
  if (slot == kNoSlot)
    throw std::logic_error(fmt::format("TeamAssembler: robot {} runs a schema needing sensor {} it does not have",
                                       team_.robot(robot).id, team_.sensor(sensor).name));
  return slot;
}

std::uint32_t TeamAssembler::addNode(const SchemaInstance& n) {
  const auto id = solution_.add(n);
  byRobot_[n.robot].push_back(id);
  if (n.about != kNoId) ++aboutCount_[n.about];
  touch(n.robot);
  inHead_.push_back(kNoId);
  if (n.role == Role::Send) {
    nodeOutput_.push_back({kNoId, kNoId});
  } else {
    const TypeId out = team_.outputOf(n.schema, n.role);
    nodeOutput_.push_back({out, team_.isOther(out) ? n.about : n.robot});
  }
  const Schema& s = team_.schema(n.schema);
  cost_ += s.cost;
  for (SensorId x : s.sensors)
    if (sensorUse_[usedSensorSlot(n.robot, x)]++ == 0) cost_ += team_.sensor(x).cost;
  log_.push_back({Op::Node, id, 0});
  version_ = ++versions_;
  return id;
}

void TeamAssembler::addEdge(NodeRef from, NodeRef to, TypeId info) {
  solution_.connect(from, to, info);
  const auto e = static_cast<std::uint32_t>(solution_.edges.size() - 1);
  if (!to.isGoal()) {
    inNext_.push_back(inHead_[to.index]);
    inHead_[to.index] = e;
    touch(solution_.nodes[to.index].robot);
  } else {
    inNext_.push_back(kNoId);
  }
  log_.push_back({Op::Edge, 0, 0});
  version_ = ++versions_;
}

bool TeamAssembler::addTarget(RobotId sender, RobotId receiver) {
  auto& t = targets_[sender];
  if (t.count(receiver)) return true;
  if (static_cast<int>(t.size()) >= team_.limits().maxHelp) return false;
  t.insert(receiver);
  log_.push_back({Op::Target, sender, receiver});
  version_ = ++versions_;
  return true;
}

bool TeamAssembler::canTarget(RobotId sender, RobotId receiver) const {
  const auto& t = targets_[sender];
  return static_cast<int>(t.size()) < team_.limits().maxHelp || t.count(receiver) > 0;
}

void TeamAssembler::rollback(Mark m) {
  while (log_.size() > m.log) {
    const LogEntry e = log_.back();
    log_.pop_back();
    switch (e.op) {
      case Op::Node: {
        const SchemaInstance n = solution_.nodes.back();
        byRobot_[n.robot].pop_back();
        if (n.about != kNoId) --aboutCount_[n.about];
        untouch(n.robot);
        inHead_.pop_back();
        nodeOutput_.pop_back();
        const Schema& s = team_.schema(n.schema);
        cost_ -= s.cost;
        for (SensorId x : s.sensors)
          if (--sensorUse_[usedSensorSlot(n.robot, x)] == 0) cost_ -= team_.sensor(x).cost;
        solution_.nodes.pop_back();
        break;
      }
      case Op::Edge: {
        const SolutionEdge ed = solution_.edges.back();
        if (!ed.to.isGoal()) inHead_[ed.to.index] = inNext_.back(), untouch(solution_.nodes[ed.to.index].robot);
        inNext_.pop_back();
        solution_.edges.pop_back();
        break;
      }
      case Op::Target: targets_[e.a].erase(e.b); break;
      case Op::Served: served_[e.a] = false; break;
    }
  }
  if (solution_.nodes.empty()) cost_ = 0;  // no drift from repeated sums
  version_ = m.version;
}

std::optional<std::uint32_t> TeamAssembler::materialize(std::uint16_t k) {
  if (memo_[k]) return memo_[k];
  const auto& t = ps_->nodes[k];
  const RobotId about = t.about == kNoRole ? kNoId : binding_[t.about];
  const SchemaInstance inst{self_, t.schema, t.role, about};
  if (auto e = find(inst)) return memo_[k] = *e;  // already there: its inputs are fed
  std::vector<std::pair<std::uint32_t, TypeId>> feeds;
  for (const auto& e : ps_->edges)
    if (e.to == k) {
      auto f = materialize(e.from);
      if (!f) return std::nullopt;
      feeds.emplace_back(*f, e.info);
    }
  std::optional<std::uint32_t> link;
  if (t.role == Role::Receive) {
    for (const auto& d : ps_->demands) {
      if (d.receiveNode != k) continue;
      const RobotId sender = binding_[d.sender];
      link = ensureSend(sender, t.schema, binding_[d.subject]);
      if (!link || !addTarget(sender, self_)) return std::nullopt;
    }
    if (!link) return std::nullopt;
  }
  if (find(inst)) return std::nullopt;  // created meanwhile by a helper's derivation
  const auto id = addNode(inst);
  if (link) addEdge(NodeRef::instance(*link), NodeRef::instance(id), team_.schema(t.schema).send);
  for (const auto& [from, info] : feeds) addEdge(NodeRef::instance(from), NodeRef::instance(id), info);
  return memo_[k] = id;
}

double TeamAssembler::lowerBound(RobotId robot, const PotentialSolution& ps) const {
  double lb = 0;
  std::vector<SensorId> sensors;
  for (const auto& t : ps.nodes) {
    const bool present = std::any_of(byRobot_[robot].begin(), byRobot_[robot].end(), [&](std::uint32_t id) {
      const auto& n = solution_.nodes[id];
      return n.schema == t.schema && n.role == t.role;
    });
    if (present) continue;
    const Schema& sc = team_.schema(t.schema);
    lb += sc.cost;
    for (SensorId x : sc.sensors) {
      if (!sensorActive(robot, x) && std::find(sensors.begin(), sensors.end(), x) == sensors.end()) {
        sensors.push_back(x);
        lb += team_.sensor(x).cost;
      }
    }
  }
  // While nothing in the graph is about `robot`, information about it sent by a helper
  // needs a new send and a new producer there: one per sender and channel, and per sender
  // and type sent.
  if (aboutCount_[robot] == 0) {
    std::vector<std::pair<RoleIndex, SchemaId>> sends;
    std::vector<std::pair<RoleIndex, TypeId>> produced;
    for (const auto& d : ps.demands) {
      const SchemaId channel = ps.nodes[d.receiveNode].schema;
      const Schema& c = team_.schema(channel);
      if (d.subject != kSelfRole || !team_.isOther(c.send)) continue;
      if (std::find(sends.begin(), sends.end(), std::pair{d.sender, channel}) == sends.end()) {
        sends.emplace_back(d.sender, channel);
        lb += c.cost;
      }
      if (std::find(produced.begin(), produced.end(), std::pair{d.sender, c.send}) == produced.end()) {
        produced.emplace_back(d.sender, c.send);
        lb += cheapestProducer_[c.send];
      }
    }
  }
  return lb;
}

void TeamAssembler::adopt(const TeamSolution& base, const std::vector<RobotId>& served) {
  if (!solution_.nodes.empty() || !solution_.edges.empty())
    throw std::logic_error("TeamAssembler::adopt needs an empty assembler");
  for (const SchemaInstance& n : base.nodes) addNode(n);
  std::vector<bool> keep(team_.robotCount(), false);
  for (RobotId r : served) keep[r] = true;
  for (const SolutionEdge& e : base.edges) {
    if (e.to.isGoal() && !keep[e.to.index]) continue;
    addEdge(e.from, e.to, e.info);
    if (!e.to.isGoal() && !e.from.isGoal() && base.nodes[e.to.index].role == Role::Receive)
      addTarget(base.nodes[e.from.index].robot, base.nodes[e.to.index].robot);
  }
  for (RobotId r : served) {
    served_[r] = true;
    log_.push_back({Op::Served, r, 0});
  }
  version_ = ++versions_;
}

bool TeamAssembler::assign(RobotId robot, const PotentialSolution& ps, const std::vector<RobotId>& helperOrder) {
  if (served_[robot] || interrupted_) return false;
  self_ = robot;
  ps_ = &ps;
  binding_.assign(ps.roles, kNoId);
  binding_[kSelfRole] = robot;
  subteam_.assign(1, robot);
  orderPositionsValid_ = false;
  orderDemands();
  if (sendOwners_.size() > kMemoEntries)  // verdicts point into it
    sendOwners_.clear(), verdicts_.clear(), verdictsVersion_ = ~std::uint64_t{0};
  if (sendCost_.size() > kMemoEntries) sendCost_.clear();
  roleVerdicts_.assign(ps.roles, nullptr);
  for (RoleIndex role = 1; role < ps.roles; ++role) roleVerdicts_[role] = verdictsFor(role);
  if (!bindRoles(1, helperOrder)) return false;
  served_[robot] = true;
  log_.push_back({Op::Served, robot, 0});
  version_ = ++versions_;
  return true;
}

}  // namespace sbcorla
