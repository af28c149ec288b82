#include "sbcorla/search/team_assembler.hpp"

#include <algorithm>
#include <stdexcept>

#include "assembler_constants.hpp"

// What a helper can derive and send from its own instances, found by trials and kept per
// robot stamp, and whom what it sends draws on.

namespace sbcorla {

using detail::kFreshSubject;
using detail::kHelperDepth;
using detail::kInf;

void TeamAssembler::touch(RobotId r) {
  stampLog_.push_back(robotStamp_[r]);
  robotStamp_[r] = ++stamps_;
}

void TeamAssembler::untouch(RobotId r) {
  robotStamp_[r] = stampLog_.back();
  stampLog_.pop_back();
}

std::uint32_t TeamAssembler::subjectKey(RobotId sender, SchemaId channel, RobotId subject,
                                        std::vector<RobotId>& fresh) const {
  // What a helper derives and sends depends on its own instances only: every subject it
  // holds nothing about gives the same trial (written by order of first appearance, since
  // two sends about one subject may share what they derive).
  if (!team_.isOther(team_.schema(channel).send) || subject == sender) return subject;
  for (auto id : byRobot_[sender])
    if (solution_.nodes[id].about == subject) return subject;
  auto it = std::find(fresh.begin(), fresh.end(), subject);
  if (it == fresh.end()) it = fresh.insert(fresh.end(), subject);
  return kFreshSubject - static_cast<std::uint32_t>(it - fresh.begin());
}

double TeamAssembler::sendCost(RobotId sender, SchemaId channel, RobotId subject) const {
  freshSubjects_.clear();
  const std::uint32_t who = subjectKey(sender, channel, subject, freshSubjects_);
  const std::uint64_t key =
      (static_cast<std::uint64_t>(sender) * team_.schemas().size() + channel) * (team_.robotCount() + 1) +
      (who == kFreshSubject ? team_.robotCount() : who);
  auto [it, added] = sendCost_.try_emplace(key, 0.0, 0);
  if (!added && it->second.second == robotStamp_[sender]) return it->second.first;
  const Schema& c = team_.schema(channel);
  const RobotId about = team_.isOther(c.send) ? subject : kNoId;
  const double cost = find({sender, channel, Role::Send, about}) ? 0 : planCost(sender, c.send, subject, kHelperDepth);
  it->second = {cost, robotStamp_[sender]};
  return cost;
}

std::optional<std::uint32_t> TeamAssembler::find(const SchemaInstance& n) const {
  for (auto id : byRobot_[n.robot])
    if (solution_.nodes[id] == n) return id;
  return std::nullopt;
}

std::optional<std::uint32_t> TeamAssembler::existingProducer(RobotId robot, TypeId type, RobotId subject) const {
  for (auto id : byRobot_[robot])
    if (nodeOutput_[id].type == type && nodeOutput_[id].subject == subject) return id;
  return std::nullopt;
}

std::size_t TeamAssembler::memoSlot(TypeId type, RobotId subject, int depth) const {
  // planCostMemo's recursion passes on the step's robot, its subject or none, nothing else.
  std::size_t who = 0;
  if (subject == kNoId)
    who = 2;
  else if (subject == planSubject_)
    who = 1;
  else if (subject != planRobot_)
    throw std::logic_error("TeamAssembler: a plan step met a subject other than its robot's and its own");
  return (type * 3 + who) * (kHelperDepth + 1) + static_cast<std::size_t>(depth);
}

void TeamAssembler::newPlan(RobotId robot, RobotId subject) const {
  planRobot_ = robot;
  planSubject_ = subject;
  const std::size_t size = team_.infoTypes().size() * 3 * (kHelperDepth + 1);
  if (memoStamp_.size() != size)
    memoStamp_.assign(size, 0), memoValue_.assign(size, 0), memoChoice_.assign(size, kNoId), memoGeneration_ = 0;
  if (++memoGeneration_ == 0) std::fill(memoStamp_.begin(), memoStamp_.end(), 0), memoGeneration_ = 1;
}

double TeamAssembler::planCost(RobotId robot, TypeId type, RobotId subject, int depth) const {
  newPlan(robot, subject);
  return planCostMemo(robot, type, subject, depth);
}

double TeamAssembler::planCostMemo(RobotId robot, TypeId type, RobotId subject, int depth) const {
  if (depth <= 0) return existingProducer(robot, type, subject) ? 0 : kInf;
  const std::size_t slot = memoSlot(type, subject, depth);
  if (memoStamp_[slot] == memoGeneration_) return memoValue_[slot];
  memoStamp_[slot] = memoGeneration_;
  if (existingProducer(robot, type, subject)) return memoValue_[slot] = 0, memoChoice_[slot] = kNoId, 0;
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
  // What feeds this node, on a stack shared by the recursion (no allocation per node).
  const std::size_t base = buildFeeds_.size();
  const auto done = [&](std::optional<std::uint32_t> r) {
    buildFeeds_.resize(base);
    return r;
  };
  for (TypeId in : s.inputs) {
    auto f = build(robot, in, team_.isOther(in) ? about : robot, depth - 1);
    if (!f) return done(std::nullopt);
    buildFeeds_.push_back(*f);
  }
  if (find({robot, choice, Role::None, about})) return done(std::nullopt);  // built meanwhile: inconsistent
  const auto id = addNode({robot, choice, Role::None, about});
  for (std::size_t i = 0; i < s.inputs.size(); ++i)
    addEdge(NodeRef::instance(buildFeeds_[base + i]), NodeRef::instance(id), s.inputs[i]);
  return done(id);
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

const std::vector<RobotId>* TeamAssembler::sendOwners(RobotId sender, const std::vector<std::uint16_t>& demands) {
  std::vector<std::uint32_t>& key = ownersKey_;
  key.assign(1, sender);
  freshSubjects_.clear();
  for (auto k : demands) {
    const auto& d = ps_->demands[k];
    const SchemaId channel = ps_->nodes[d.receiveNode].schema;
    key.push_back(channel);
    key.push_back(subjectKey(sender, channel, binding_[d.subject], freshSubjects_));
  }
  auto [it, added] = sendOwners_.try_emplace(key);
  if (added || it->second.stamp != robotStamp_[sender]) {
    // A trial: build the sends in the order assigning builds them, see whom they draw on, undo.
    const Mark m = mark();
    std::vector<std::uint32_t> sends;
    for (auto k : demands) {
      const auto& d = ps_->demands[k];
      const auto node = ensureSend(sender, ps_->nodes[d.receiveNode].schema, binding_[d.subject]);
      if (!node) break;
      sends.push_back(*node);
    }
    std::optional<std::vector<RobotId>> owners;
    if (sends.size() == demands.size()) owners = closureOwners(sends);
    rollback(m);
    it->second = {robotStamp_[sender], std::move(owners)};
  }
  return it->second.owners ? &*it->second.owners : nullptr;
}

template <class Visit>
void TeamAssembler::visitUpstream(const std::vector<std::uint32_t>& from, Visit&& visit) const {
  // Seen marks are stamps (no clearing per call); the stack is kept between calls.
  if (visitStamp_.size() < solution_.nodes.size()) visitStamp_.resize(solution_.nodes.size() * 2, 0);
  if (++visitGeneration_ == 0) std::fill(visitStamp_.begin(), visitStamp_.end(), 0), visitGeneration_ = 1;
  std::vector<std::uint32_t>& stack = visitStack_;
  stack.clear();
  const auto push = [&](std::uint32_t v) {
    if (visitStamp_[v] != visitGeneration_) visitStamp_[v] = visitGeneration_, stack.push_back(v);
  };
  for (auto v : from) push(v);
  while (!stack.empty()) {
    const auto v = stack.back();
    stack.pop_back();
    if (!visit(solution_.nodes[v])) return;
    for (auto e = inHead_[v]; e != kNoId; e = inNext_[e]) push(solution_.edges[e].from.index);
  }
}

std::vector<RobotId> TeamAssembler::closureOwners(const std::vector<std::uint32_t>& from) const {
  // More owners than a subteam admits fail every check they take part in: the walk stops there.
  const auto cap = static_cast<std::size_t>(std::max(team_.limits().maxSubteam, 0)) + 1;
  std::vector<RobotId> robots;
  visitUpstream(from, [&](const SchemaInstance& n) {
    if (std::find(robots.begin(), robots.end(), n.robot) == robots.end()) robots.push_back(n.robot);
    return robots.size() < cap;
  });
  return robots;
}

bool TeamAssembler::withinSubteam(RobotId robot, const std::vector<std::uint32_t>& goalFeeders) const {
  auto robots = closureOwners(goalFeeders);
  if (std::find(robots.begin(), robots.end(), robot) == robots.end()) robots.push_back(robot);
  return static_cast<int>(robots.size()) <= team_.limits().maxSubteam;
}

bool TeamAssembler::reliableEnough(const std::vector<std::uint32_t>& goalFeeders) const {
  if (!minSuccess_) return true;
  double p = 1.0;
  visitUpstream(goalFeeders, [&](const SchemaInstance& n) {
    p *= estimates_.of(team_, n.robot, n.schema);
    return true;
  });
  return p >= *minSuccess_ - 1e-12;
}

}  // namespace sbcorla
