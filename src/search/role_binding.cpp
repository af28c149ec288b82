#include "sbcorla/search/team_assembler.hpp"

#include <algorithm>

#include "assembler_constants.hpp"

// Binding a potential solution's helper roles to robots: what each role checks, what is
// kept of each robot per role, and the search over bindings.

namespace sbcorla {

using detail::kInf;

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

bool TeamAssembler::poll() {
  constexpr std::uint32_t kPollEvery = 256;  // a clock read per this many bindings tried
  if (!interrupted_ && watch_ && ++polls_ % kPollEvery == 0 && watch_->checkInherited()) interrupted_ = true;
  return interrupted_;
}

bool TeamAssembler::fitsRole(std::size_t role) {
  // A sender must have the channel and be able to produce what it sends (checked as soon
  // as the subject is bound).
  for (const auto& d : ps_->demands) {
    if (d.sender != role && !(d.subject == role && d.sender < role)) continue;
    const RobotId sender = binding_[d.sender];
    const SchemaId channel = ps_->nodes[d.receiveNode].schema;
    if (!team_.hasSchema(sender, channel) || !canTarget(sender, self_)) return false;
    if (d.subject <= role && sendCost(sender, channel, binding_[d.subject]) == kInf) return false;
  }
  return true;
}

void TeamAssembler::judge(std::size_t role, bool sends, RoleVerdict& verdict) {
  // What the robot bound to `role` would bring to a subteam of the served robot alone.
  const RobotId r = binding_[role];
  bool ok = fitsRole(role);
  if (ok && trialsExact_ && demandsReady_[role] == role && !demandOrder_[role].empty())
    ok = (verdict.owners = sendOwners(r, demandOrder_[role])) != nullptr;
  if (ok) {
    std::vector<RobotId> alone{self_};
    if (sends && r != self_) alone.push_back(r);
    if (verdict.owners)
      for (RobotId o : *verdict.owners)
        if (std::find(alone.begin(), alone.end(), o) == alone.end()) alone.push_back(o);
    ok = static_cast<int>(alone.size()) <= team_.limits().maxSubteam;
  }
  verdict.state = ok ? 1 : 2;
}

void TeamAssembler::joinSubteam(RobotId r) {
  if (std::find(subteam_.begin(), subteam_.end(), r) == subteam_.end()) subteam_.push_back(r);
}

bool TeamAssembler::subteamStaysWithin(std::size_t role) {
  // Robots certainly in the served robot's subteam once `role` is bound: the senders of the
  // demands now bound and the owners of what each helper's sends draw on, once all of them
  // are bound. A helper builds its sends from the state this search started from and its
  // own earlier sends (the served robot's nodes do not change what it derives), so a
  // trial in that state and in the same order is exact.
  for (const auto& d : ps_->demands)
    if (d.sender == role) joinSubteam(binding_[d.sender]);
  if (trialsExact_) {
    for (RoleIndex sender = 1; sender < ps_->roles; ++sender) {
      if (demandsReady_[sender] != role || demandOrder_[sender].empty()) continue;
      const auto* owners = sendOwners(binding_[sender], demandOrder_[sender]);
      if (!owners) return false;
      for (RobotId r : *owners) joinSubteam(r);
    }
  }
  return static_cast<int>(subteam_.size()) <= team_.limits().maxSubteam;
}

std::vector<TeamAssembler::RoleVerdict>* TeamAssembler::verdictsFor(RoleIndex role) {
  if (verdictsVersion_ != version_ || verdictsSelf_ != self_)
    verdicts_.clear(), verdictsVersion_ = version_, verdictsSelf_ = self_;
  // Everything binding the role checks: the demands fitsRole reads and, when its sends are
  // tried, what they send about whom, with the role written as 1 and the served robot as 0.
  // A demand that involves another helper role makes the verdict depend on that role's
  // binding: none then.
  const auto local = [&](RoleIndex x) { return x == kSelfRole || x == role; };
  const auto written = [&](RoleIndex x) { return x == role ? 1U : 0U; };
  std::vector<std::uint32_t>& key = verdictsKey_;
  key.assign(1, trialsExact_ && demandsReady_[role] == role ? 1U : 0U);
  for (const auto& d : ps_->demands)
    if (d.sender == role || (d.subject == role && d.sender < role)) {
      if (!local(d.sender) || !local(d.subject)) return nullptr;
      key.insert(key.end(), {written(d.sender), written(d.subject), ps_->nodes[d.receiveNode].schema});
    }
  key.push_back(kNoId);
  if (key[0] == 1)
    for (auto k : demandOrder_[role]) {
      const auto& d = ps_->demands[k];
      key.insert(key.end(), {ps_->nodes[d.receiveNode].schema, written(d.subject)});
    }
  auto& verdicts = verdicts_[key];
  verdicts.resize(team_.robotCount());
  return &verdicts;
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
  // What is known of each robot in a role whose checks involve no other helper role is
  // kept (verdictsFor): a role is entered once per binding of the roles before it.
  std::vector<RoleVerdict>* verdicts = roleVerdicts_[role];
  const bool sends = std::any_of(ps_->demands.begin(), ps_->demands.end(),
                                 [&](const PotentialSolution::Demand& d) { return d.sender == role; });
  const auto attempt = [&](RobotId r, bool isFresh) {
    binding_[role] = r;
    RoleVerdict* known = verdicts ? &(*verdicts)[r] : nullptr;
    if (known && known->state == 0) {
      judge(role, sends, *known);
      // A judgement may build and undo a helper's sends (milliseconds on a large team's
      // plan): it counts towards the next clock read as much as a cached verdict does.
      if (poll()) return false;
    }
    if (known && known->state == 2) {
      if (isFresh) failedClasses.push_back(sensorClass_[r]);
      return false;
    }
    const std::size_t subteamSize = subteam_.size();
    bool within = false;
    if (known) {
      if (sends) joinSubteam(r);
      if (known->owners)
        for (RobotId o : *known->owners) joinSubteam(o);
      within = static_cast<int>(subteam_.size()) <= team_.limits().maxSubteam;
    } else {
      within = fitsRole(role) && subteamStaysWithin(role);
    }
    if (within && bindRoles(role + 1, helperOrder)) return true;
    subteam_.resize(subteamSize);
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
  // A robot without a channel the role sends on fails it whatever the plan holds, and so
  // does its class: where few robots have the channels (application C's links, two robots
  // each), only they are walked, in the helper order, which keeps one ordering of ten
  // thousand robots from trying every robot for every robot.
  const std::vector<RobotId>* few = sends ? channelHolders(static_cast<RoleIndex>(role), helperOrder) : nullptr;
  for (RobotId r : few ? *few : helperOrder) {
    if (bound(r)) continue;
    const bool isFresh = fresh(r);
    if (isFresh && classFailed(r)) continue;
    if (poll()) return false;
    if (attempt(r, isFresh)) return true;
    if (interrupted_) return false;
  }
  return false;
}

const std::vector<RobotId>* TeamAssembler::channelHolders(RoleIndex role, const std::vector<RobotId>& helperOrder) {
  constexpr std::size_t kFewShare = 8;  // walk the holders when fewer than 1/8 of the order
  std::vector<SchemaId> channels;
  for (const auto& d : ps_->demands)
    if (d.sender == role) channels.push_back(ps_->nodes[d.receiveNode].schema);
  if (channels.empty()) return nullptr;
  const SchemaId rarest = *std::min_element(channels.begin(), channels.end(), [&](SchemaId a, SchemaId b) {
    return schemaHolders_[a].size() < schemaHolders_[b].size();
  });
  if (schemaHolders_[rarest].size() * kFewShare >= helperOrder.size()) return nullptr;
  const std::vector<std::size_t>& pos = orderPositions(helperOrder);
  if (roleHolders_.size() <= role) roleHolders_.resize(role + 1);
  std::vector<RobotId>& out = roleHolders_[role];
  out.clear();
  for (RobotId r : schemaHolders_[rarest])
    if (pos[r] < helperOrder.size() &&
        std::all_of(channels.begin(), channels.end(), [&](SchemaId c) { return team_.hasSchema(r, c); }))
      out.push_back(r);
  std::sort(out.begin(), out.end(), [&](RobotId a, RobotId b) { return pos[a] < pos[b]; });
  return &out;
}

const std::vector<std::size_t>& TeamAssembler::orderPositions(const std::vector<RobotId>& helperOrder) {
  // Computed again only for another order (callers pass the same one assign after assign).
  if (!orderPositionsValid_) {
    if (orderPositionsOf_ != helperOrder) {
      orderPositions_.assign(team_.robotCount(), helperOrder.size());
      for (std::size_t i = 0; i < helperOrder.size(); ++i) orderPositions_[helperOrder[i]] = i;
      orderPositionsOf_ = helperOrder;
    }
    orderPositionsValid_ = true;
  }
  return orderPositions_;
}

}  // namespace sbcorla
