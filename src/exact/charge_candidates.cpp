#include "charge_candidates.hpp"

namespace sbcorla::detail {

namespace {
constexpr RobotId kAny = kNoId - 1;  // a goal's `other` input: about any robot but its own
}  // namespace

ChargeCandidates::ChargeCandidates(const Problem& p, const Termination* stop)
    : team_(p.team), n_(static_cast<RobotId>(p.team.robotCount())) {
  constexpr std::size_t kCheckEvery = 1024;  // instances expanded between checks
  for (RobotId r = 0; r < n_; ++r) {
    goals_.emplace_back(&arena_);
    for (TypeId t : p.task.required) goals_[r].push_back(producers(r, t, team_.isOther(t) ? kAny : r));
  }
  for (std::size_t expanded = 0; !pending_.empty(); ++expanded) {
    if (stop && expanded % kCheckEvery == 0 && (stop->checkInherited() || stop->memoryPressure())) {
      stoppedBy_ = stop->memoryPressure() ? StopReason::MemoryLimit : StopReason::Cancelled;
      return;
    }
    const std::size_t v = pending_.back();
    pending_.pop_back();
    const SchemaInstance inst = instances_[v];
    Needs needs(&arena_);
    needs.reserve(inst.role == Role::Receive ? 1 : team_.inputsOf(inst.schema, inst.role).size());
    if (inst.role == Role::Receive) {
      needs.push_back(senders(inst));
    } else {
      for (TypeId in : team_.inputsOf(inst.schema, inst.role))
        needs.push_back(producers(inst.robot, in, team_.isOther(in) ? inst.about : inst.robot));
    }
    needs_[v] = std::move(needs);
  }
}

std::uint32_t ChargeCandidates::id(const SchemaInstance& i) {
  const auto [it, added] = ids_.try_emplace(std::make_tuple(i.robot, i.schema, i.role, i.about),
                                            static_cast<std::uint32_t>(instances_.size()));
  if (added) {
    instances_.push_back(i);
    needs_.emplace_back(&arena_);
    pending_.push_back(it->second);
  }
  return it->second;
}

/// Instances on h producing type t about q (kAny: about any robot but h).
ChargeCandidates::Ids ChargeCandidates::producers(RobotId h, TypeId t, RobotId q) {
  const auto key = std::make_tuple(h, t, q);
  if (const auto it = producers_.find(key); it != producers_.end()) return it->second;
  Ids out;  // built on the heap, stored in the arena once complete
  for (SchemaId s : team_.schemasOf(h)) {
    const Schema& schema = team_.schema(s);
    if (schema.isCommunication()) {
      if (schema.receive != t) continue;
      if (!team_.isOther(schema.receive)) {
        if (q == h) out.push_back(id({h, s, Role::Receive, kNoId}));
      } else {
        for (RobotId about = 0; about < n_; ++about)
          if (about != h && (q == kAny || q == about)) out.push_back(id({h, s, Role::Receive, about}));
      }
      continue;
    }
    if (schema.output != t) continue;
    if (!team_.isRelational(s, Role::None)) {
      if (q == h) out.push_back(id({h, s, Role::None, kNoId}));
    } else if (team_.isOther(t)) {
      for (RobotId about = 0; about < n_; ++about)
        if (about != h && (q == kAny || q == about)) out.push_back(id({h, s, Role::None, about}));
    } else if (q == h) {
      for (RobotId about = 0; about < n_; ++about)
        if (about != h) out.push_back(id({h, s, Role::None, about}));
    }
  }
  producers_.emplace(key, out);  // copied into the arena
  return out;
}

/// The send instances a receive may be linked to (spec section 3's link rule).
ChargeCandidates::Ids ChargeCandidates::senders(const SchemaInstance& r) {
  const bool sendOther = team_.isOther(team_.schema(r.schema).send);
  Ids out;  // built on the heap, stored in the arena once complete
  for (RobotId j = 0; j < n_; ++j) {
    if (j == r.robot || !team_.hasSchema(j, r.schema)) continue;
    RobotId sendAbout = kNoId;
    if (r.about == kNoId) {
      if (!sendOther) continue;
      sendAbout = r.robot;
    } else if (!sendOther) {
      if (j != r.about) continue;
    } else {
      if (j == r.about) continue;
      sendAbout = r.about;
    }
    out.push_back(id({j, r.schema, Role::Send, team_.isRelational(r.schema, Role::Send) ? sendAbout : kNoId}));
  }
  return out;
}

}  // namespace sbcorla::detail
