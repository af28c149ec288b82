#include "sbcorla/search/team_assembler.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>

namespace sbcorla {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kHelperDepth = 4;  // how deep a helper may derive what it sends
}  // namespace

TeamAssembler::TeamAssembler(const Problem& problem)
    : team_(problem.team),
      byRobot_(problem.team.robotCount()),
      targets_(problem.team.robotCount()),
      sensorUse_(problem.team.robotCount() * problem.team.sensors().size(), 0),
      served_(problem.team.robotCount(), false),
      sensorClass_(problem.team.robotCount()),
      minSuccess_(problem.task.minSuccess),
      estimates_(problem.estimates) {
  std::map<std::vector<SensorId>, std::uint32_t> classes;
  for (RobotId r = 0; r < team_.robotCount(); ++r)
    sensorClass_[r] =
        classes.try_emplace(team_.robot(r).sensors, static_cast<std::uint32_t>(classes.size())).first->second;
  // A robot with estimates of its own is not interchangeable with its sensor twins.
  auto next = static_cast<std::uint32_t>(classes.size());
  RobotId last = kNoId;
  for (const auto& [key, p] : estimates_.overrides())
    if (key.first != last && key.first < sensorClass_.size()) sensorClass_[last = key.first] = next++;
}

std::uint32_t TeamAssembler::addNode(const SchemaInstance& n) {
  const auto id = solution_.add(n);
  byRobot_[n.robot].push_back(id);
  inHead_.push_back(kNoId);
  const Schema& s = team_.schema(n.schema);
  cost_ += s.cost;
  for (SensorId x : s.sensors)
    if (sensorUse_[n.robot * team_.sensors().size() + x]++ == 0) cost_ += team_.sensor(x).cost;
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
        inHead_.pop_back();
        const Schema& s = team_.schema(n.schema);
        cost_ -= s.cost;
        for (SensorId x : s.sensors)
          if (--sensorUse_[n.robot * team_.sensors().size() + x] == 0) cost_ -= team_.sensor(x).cost;
        solution_.nodes.pop_back();
        break;
      }
      case Op::Edge: {
        const SolutionEdge ed = solution_.edges.back();
        if (!ed.to.isGoal()) inHead_[ed.to.index] = inNext_.back();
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

double TeamAssembler::sendCost(RobotId sender, SchemaId channel, RobotId subject) const {
  if (sendCostVersion_ != version_) sendCost_.clear(), sendCostVersion_ = version_;
  const std::uint64_t key =
      (static_cast<std::uint64_t>(sender) * team_.schemas().size() + channel) * (team_.robotCount() + 1) + subject;
  if (auto it = sendCost_.find(key); it != sendCost_.end()) return it->second;
  const Schema& c = team_.schema(channel);
  const RobotId about = team_.isOther(c.send) ? subject : kNoId;
  const double cost = find({sender, channel, Role::Send, about}) ? 0 : planCost(sender, c.send, subject, kHelperDepth);
  sendCost_.emplace(key, cost);
  return cost;
}

std::optional<std::uint32_t> TeamAssembler::find(const SchemaInstance& n) const {
  for (auto id : byRobot_[n.robot])
    if (solution_.nodes[id] == n) return id;
  return std::nullopt;
}

RobotId TeamAssembler::outputSubject(std::uint32_t node) const {
  const auto& n = solution_.nodes[node];
  return team_.isOther(team_.outputOf(n.schema, n.role)) ? n.about : n.robot;
}

std::optional<std::uint32_t> TeamAssembler::existingProducer(RobotId robot, TypeId type, RobotId subject) const {
  for (auto id : byRobot_[robot]) {
    const auto& n = solution_.nodes[id];
    if (n.role != Role::Send && team_.outputOf(n.schema, n.role) == type && outputSubject(id) == subject) return id;
  }
  return std::nullopt;
}

std::size_t TeamAssembler::memoSlot(TypeId type, RobotId subject, int depth) const {
  const std::size_t who = subject == kNoId ? team_.robotCount() : subject;
  return (type * (team_.robotCount() + 1) + who) * (kHelperDepth + 1) + static_cast<std::size_t>(depth);
}

void TeamAssembler::newPlan() const {
  const std::size_t size = team_.infoTypes().size() * (team_.robotCount() + 1) * (kHelperDepth + 1);
  if (memoStamp_.size() != size)
    memoStamp_.assign(size, 0), memoValue_.assign(size, 0), memoChoice_.assign(size, kNoId), memoGeneration_ = 0;
  if (++memoGeneration_ == 0) std::fill(memoStamp_.begin(), memoStamp_.end(), 0), memoGeneration_ = 1;
}

double TeamAssembler::planCost(RobotId robot, TypeId type, RobotId subject, int depth) const {
  newPlan();
  return planCostMemo(robot, type, subject, depth);
}

double TeamAssembler::planCostMemo(RobotId robot, TypeId type, RobotId subject, int depth) const {
  if (existingProducer(robot, type, subject)) return 0;
  if (depth <= 0) return kInf;
  const std::size_t slot = memoSlot(type, subject, depth);
  if (memoStamp_[slot] == memoGeneration_) return memoValue_[slot];
  SchemaId choice = kNoId;
  double best = kInf;
  for (SchemaId sc : team_.schemasOf(robot)) {
    const Schema& s = team_.schema(sc);
    if (s.isCommunication() || s.output != type) continue;
    RobotId about = kNoId;
    if (team_.isOther(type)) {
      if (subject == robot) continue;
      about = subject;
    } else if (subject != robot || team_.isRelational(sc, Role::None)) {
      continue;  // a helper chooses no partners of its own
    }
    double c = s.cost;
    for (SensorId x : s.sensors)
      if (!sensorActive(robot, x)) c += team_.sensor(x).cost;
    for (TypeId in : s.inputs) {
      c += planCostMemo(robot, in, team_.isOther(in) ? about : robot, depth - 1);
      if (c >= best) break;
    }
    if (c < best) best = c, choice = sc;
  }
  memoStamp_[slot] = memoGeneration_;
  memoValue_[slot] = best;
  memoChoice_[slot] = choice;
  return best;
}

std::optional<std::uint32_t> TeamAssembler::produce(RobotId robot, TypeId type, RobotId subject, int depth) {
  // Plan once (memoised argmin over the helper's schemas), then build the plan.
  if (planCost(robot, type, subject, depth) == kInf) return std::nullopt;
  return build(robot, type, subject, depth);
}

std::optional<std::uint32_t> TeamAssembler::build(RobotId robot, TypeId type, RobotId subject, int depth) {
  if (auto e = existingProducer(robot, type, subject)) return e;
  const SchemaId choice = memoChoice_[memoSlot(type, subject, depth)];
  if (depth <= 0 || choice == kNoId) return std::nullopt;
  const Schema& s = team_.schema(choice);
  const RobotId about = team_.isOther(type) ? subject : kNoId;
  std::vector<std::uint32_t> feeds;
  for (TypeId in : s.inputs) {
    auto f = build(robot, in, team_.isOther(in) ? about : robot, depth - 1);
    if (!f) return std::nullopt;
    feeds.push_back(*f);
  }
  if (find({robot, choice, Role::None, about})) return std::nullopt;  // built meanwhile: inconsistent
  const auto id = addNode({robot, choice, Role::None, about});
  for (std::size_t i = 0; i < feeds.size(); ++i)
    addEdge(NodeRef::instance(feeds[i]), NodeRef::instance(id), s.inputs[i]);
  return id;
}

std::optional<std::uint32_t> TeamAssembler::ensureSend(RobotId sender, SchemaId channel, RobotId subject) {
  const Schema& c = team_.schema(channel);
  if (!team_.hasSchema(sender, channel)) return std::nullopt;
  const RobotId about = team_.isOther(c.send) ? subject : kNoId;
  if (about == sender) return std::nullopt;
  if (!team_.isOther(c.send) && subject != sender) return std::nullopt;
  if (auto s = find({sender, channel, Role::Send, about})) return s;
  auto producer = produce(sender, c.send, subject, kHelperDepth);
  if (!producer) return std::nullopt;
  const auto id = addNode({sender, channel, Role::Send, about});
  addEdge(NodeRef::instance(*producer), NodeRef::instance(id), c.send);
  return id;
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
  return lb;
}

bool TeamAssembler::withinSubteam(RobotId robot, const std::vector<std::uint32_t>& goalFeeders) const {
  auto robots = closureOwners(goalFeeders);
  if (std::find(robots.begin(), robots.end(), robot) == robots.end()) robots.push_back(robot);
  return static_cast<int>(robots.size()) <= team_.limits().maxSubteam;
}

const std::vector<RobotId>* TeamAssembler::sendOwners(RobotId sender, const std::vector<std::uint16_t>& demands) {
  if (sendOwnersVersion_ != version_) sendOwners_.clear(), sendOwnersVersion_ = version_;
  std::vector<std::uint32_t>& key = ownersKey_;
  key.assign(1, sender);
  for (auto k : demands) {
    const auto& d = ps_->demands[k];
    key.push_back(ps_->nodes[d.receiveNode].schema);
    key.push_back(binding_[d.subject]);
  }
  auto it = sendOwners_.find(key);
  if (it == sendOwners_.end()) {
    // A trial: build the sends in the order assigning builds them, see whom they draw on, undo.
    const Mark m = mark();
    std::vector<std::uint32_t> sends;
    for (std::size_t i = 1; i < key.size(); i += 2) {
      const auto node = ensureSend(sender, key[i], key[i + 1]);
      if (!node) break;
      sends.push_back(*node);
    }
    std::optional<std::vector<RobotId>> owners;
    if (sends.size() == demands.size()) owners = closureOwners(sends);
    rollback(m);
    it = sendOwners_.emplace(key, std::move(owners)).first;
  }
  return it->second ? &*it->second : nullptr;
}

void TeamAssembler::orderDemands() {
  // The order in which materialize() reaches the receive nodes (post-order from the goals)
  // and so builds each helper's sends.
  demandOrder_.assign(ps_->roles, {});
  demandsReady_.assign(ps_->roles, 0);
  std::vector<bool> seen(ps_->nodes.size(), false);
  const auto visit = [&](auto&& self, std::uint16_t k) -> void {
    if (seen[k]) return;
    seen[k] = true;
    for (const auto& e : ps_->edges)
      if (e.to == k) self(self, e.from);
    for (std::size_t i = 0; i < ps_->demands.size(); ++i) {
      const auto& d = ps_->demands[i];
      if (d.receiveNode != k) continue;
      demandOrder_[d.sender].push_back(static_cast<std::uint16_t>(i));
      demandsReady_[d.sender] = std::max({demandsReady_[d.sender], d.sender, d.subject});
    }
  };
  for (const auto& g : ps_->goals) visit(visit, g.node);
  // A receive instance the served robot already has is reused without its demands: the
  // order above would then claim sends that are never built.
  trialsExact_ = std::none_of(byRobot_[self_].begin(), byRobot_[self_].end(),
                              [&](std::uint32_t id) { return solution_.nodes[id].role == Role::Receive; });
}

template <class Visit>
void TeamAssembler::visitUpstream(const std::vector<std::uint32_t>& from, Visit&& visit) const {
  std::vector<bool> seen(solution_.nodes.size(), false);
  std::vector<std::uint32_t> stack;
  for (auto v : from)
    if (!seen[v]) seen[v] = true, stack.push_back(v);
  while (!stack.empty()) {
    const auto v = stack.back();
    stack.pop_back();
    visit(solution_.nodes[v]);
    for (auto e = inHead_[v]; e != kNoId; e = inNext_[e]) {
      const auto u = solution_.edges[e].from.index;
      if (!seen[u]) seen[u] = true, stack.push_back(u);
    }
  }
}

std::vector<RobotId> TeamAssembler::closureOwners(const std::vector<std::uint32_t>& from) const {
  std::vector<RobotId> robots;
  visitUpstream(from, [&](const SchemaInstance& n) {
    if (std::find(robots.begin(), robots.end(), n.robot) == robots.end()) robots.push_back(n.robot);
  });
  return robots;
}

bool TeamAssembler::reliableEnough(const std::vector<std::uint32_t>& goalFeeders) const {
  if (!minSuccess_) return true;
  double p = 1.0;
  visitUpstream(goalFeeders, [&](const SchemaInstance& n) { p *= estimates_.of(team_, n.robot, n.schema); });
  return p >= *minSuccess_ - 1e-12;
}

bool TeamAssembler::subteamStaysWithin(std::size_t role) {
  // Robots certainly in the served robot's subteam once `role` is bound: the senders of the
  // demands now bound and the owners of what each helper's sends draw on, once all of them
  // are bound. A helper builds its sends from the state this search started from and its
  // own earlier sends (the served robot's nodes do not change what it derives), so a
  // trial in that state and in the same order is exact.
  const auto add = [&](RobotId r) {
    if (std::find(subteam_.begin(), subteam_.end(), r) == subteam_.end()) subteam_.push_back(r);
  };
  for (const auto& d : ps_->demands)
    if (d.sender == role) add(binding_[d.sender]);
  if (trialsExact_) {
    for (RoleIndex sender = 1; sender < ps_->roles; ++sender) {
      if (demandsReady_[sender] != role || demandOrder_[sender].empty()) continue;
      const auto* owners = sendOwners(binding_[sender], demandOrder_[sender]);
      if (!owners) return false;
      for (RobotId r : *owners) add(r);
    }
  }
  return static_cast<int>(subteam_.size()) <= team_.limits().maxSubteam;
}

std::vector<std::uint8_t>* TeamAssembler::firstRoleVerdicts() {
  if (verdictsVersion_ != version_ || verdictsSelf_ != self_)
    verdicts_.clear(), verdictsVersion_ = version_, verdictsSelf_ = self_;
  // Everything binding role 1 (whose subteam so far is the served robot alone) checks: the
  // demands "fits" reads and, when its sends are tried, what they send about whom. A demand
  // about another helper role makes the verdict depend on that role's binding: none then.
  std::vector<std::uint32_t>& key = verdictsKey_;
  key.assign(1, trialsExact_ && demandsReady_[1] == 1 ? 1U : 0U);
  for (const auto& d : ps_->demands)
    if (d.sender == 1 || (d.subject == 1 && d.sender < 1)) {
      if (d.sender > 1 || d.subject > 1) return nullptr;
      key.insert(key.end(), {d.sender, d.subject, ps_->nodes[d.receiveNode].schema});
    }
  key.push_back(kNoId);
  if (key[0] == 1)
    for (auto k : demandOrder_[1]) {
      const auto& d = ps_->demands[k];
      key.insert(key.end(), {ps_->nodes[d.receiveNode].schema, d.subject});
    }
  auto& verdicts = verdicts_[key];
  verdicts.resize(team_.robotCount(), 0);
  return &verdicts;
}

bool TeamAssembler::poll() {
  constexpr std::uint32_t kPollEvery = 256;  // a clock read per this many bindings tried
  if (!interrupted_ && watch_ && ++polls_ % kPollEvery == 0 && watch_->checkInherited()) interrupted_ = true;
  return interrupted_;
}

bool TeamAssembler::bindRoles(std::size_t role, const std::vector<RobotId>& helperOrder) {
  if (poll()) return false;
  if (role == binding_.size()) {
    const Mark m = mark();
    memo_.assign(ps_->nodes.size(), std::nullopt);
    bool ok = true;
    std::vector<std::uint32_t> feeders;
    for (const auto& g : ps_->goals) {
      auto n = materialize(g.node);
      if (!n) {
        ok = false;
        break;
      }
      addEdge(NodeRef::instance(*n), NodeRef::goal(self_), g.info);
      feeders.push_back(*n);
    }
    if (ok && withinSubteam(self_, feeders) && reliableEnough(feeders)) return true;
    rollback(m);
    return false;
  }
  // Robots that take no part in the plan yet and have the same sensors are interchangeable
  // here (swapping them maps every completion to one of the same cost and validity): once
  // one has failed in this role, the others of its class would too. At a thousand robots
  // of application B this spares millions of failing bindings, with the same answer.
  std::vector<std::uint32_t> failedClasses;
  const auto bound = [&](RobotId r) {
    const auto end = binding_.begin() + static_cast<std::ptrdiff_t>(role);
    return r == self_ || std::find(binding_.begin(), end, r) != end;
  };
  const auto fresh = [&](RobotId r) { return byRobot_[r].empty() && targets_[r].empty(); };
  const auto classFailed = [&](RobotId r) {
    return std::find(failedClasses.begin(), failedClasses.end(), sensorClass_[r]) != failedClasses.end();
  };
  // Whether robot r binds the role and the rest completes; false for a failure (and its
  // class is marked, when it is fresh) or an interruption.
  // For role 1, what is known of each robot: 2 when it fails to fit or to keep within the
  // subteam, 1 when it passes both, 0 not yet known. Deeper roles are entered once per
  // binding of the ones before, too often with too little in common to pay for a lookup
  // (measured on B-1000).
  std::vector<std::uint8_t>* verdicts = role == 1 ? firstRoleVerdicts() : nullptr;
  const auto attempt = [&](RobotId r, bool isFresh) {
    if (verdicts && (*verdicts)[r] == 2) {
      if (isFresh) failedClasses.push_back(sensorClass_[r]);
      return false;
    }
    binding_[role] = r;
    // A sender must have the channel and be able to produce what it sends (checked as
    // soon as the subject is bound).
    bool fits = true;
    for (const auto& d : ps_->demands) {
      if (d.sender != role && !(d.subject == role && d.sender < role)) continue;
      const RobotId sender = binding_[d.sender];
      const SchemaId channel = ps_->nodes[d.receiveNode].schema;
      if (!team_.hasSchema(sender, channel) || !canTarget(sender, self_)) fits = false;
      if (!fits || d.subject > role) continue;
      if (sendCost(sender, channel, binding_[d.subject]) == kInf) fits = false;
    }
    if (verdicts && !fits) (*verdicts)[r] = 2;
    if (fits) {
      const std::size_t subteamSize = subteam_.size();
      const bool within = subteamStaysWithin(role);
      if (verdicts) (*verdicts)[r] = within ? 1 : 2;
      if (within && bindRoles(role + 1, helperOrder)) return true;
      subteam_.resize(subteamSize);
    }
    if (isFresh && !interrupted_) failedClasses.push_back(sensorClass_[r]);
    return false;
  };
  // A full subteam admits no one new: a robot outside it would fail subteamStaysWithin, so
  // only its members are tried, in the helper order. A robot outside it fails (marking its
  // class): a fresh member is passed over when a fresh robot of its class comes before it.
  const bool full = static_cast<int>(subteam_.size()) >= team_.limits().maxSubteam &&
                    std::any_of(ps_->demands.begin(), ps_->demands.end(),
                                [&](const PotentialSolution::Demand& d) { return d.sender == role; });
  if (full) {
    const std::vector<std::size_t>& pos = orderPositions(helperOrder);
    std::vector<RobotId> members = subteam_;
    std::sort(members.begin(), members.end(), [&](RobotId a, RobotId b) { return pos[a] < pos[b]; });
    for (RobotId r : members) {
      if (bound(r)) continue;
      const bool isFresh = fresh(r);
      if (isFresh && classFailed(r)) continue;
      if (isFresh &&
          std::any_of(helperOrder.begin(), helperOrder.begin() + static_cast<std::ptrdiff_t>(pos[r]), [&](RobotId o) {
            return sensorClass_[o] == sensorClass_[r] && fresh(o) && !bound(o) &&
                   std::find(members.begin(), members.end(), o) == members.end();
          }))
        continue;
      if (poll()) return false;
      if (attempt(r, isFresh)) return true;
      if (interrupted_) return false;
    }
    return false;
  }
  for (RobotId r : helperOrder) {
    if (bound(r)) continue;
    const bool isFresh = fresh(r);
    if (isFresh && classFailed(r)) continue;
    if (poll()) return false;
    if (attempt(r, isFresh)) return true;
    if (interrupted_) return false;
  }
  return false;
}

const std::vector<std::size_t>& TeamAssembler::orderPositions(const std::vector<RobotId>& helperOrder) {
  if (!orderPositionsValid_) {
    orderPositions_.assign(team_.robotCount(), helperOrder.size());
    for (std::size_t i = 0; i < helperOrder.size(); ++i) orderPositions_[helperOrder[i]] = i;
    orderPositionsValid_ = true;
  }
  return orderPositions_;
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
  if (!bindRoles(1, helperOrder)) return false;
  served_[robot] = true;
  log_.push_back({Op::Served, robot, 0});
  version_ = ++versions_;
  return true;
}

}  // namespace sbcorla
