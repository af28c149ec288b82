#pragma once
// The instances that can be upstream of some goal, with what each needs, for the charged
// bounds (charged_bound.hpp): one list of possible producers per input (a receive's single
// input: the sends it may be linked to), following the derivation rules of the flow
// enumeration (flow_enumeration.cpp) without its limits (MSS, MTH, acyclicity).

#include <cstdint>
#include <map>
#include <memory_resource>
#include <optional>
#include <tuple>
#include <vector>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla::detail {

/// Millions of small nodes at 500 robots: they live in one arena, so that dropping them
/// takes milliseconds (freeing them one by one took a second past the time limit on B-500).
class ChargeCandidates {
 public:
  using Ids = std::pmr::vector<std::uint32_t>;  // instance numbers (fewer than 2^32: memory runs out first)
  using Needs = std::pmr::vector<Ids>;

  /// Stops early (complete() false) when `stop` says stop or memory is short.
  ChargeCandidates(const Problem& p, const Termination* stop);

  [[nodiscard]] bool complete() const { return !stoppedBy_; }
  [[nodiscard]] std::optional<StopReason> stoppedBy() const { return stoppedBy_; }
  [[nodiscard]] std::size_t size() const { return instances_.size(); }
  [[nodiscard]] const SchemaInstance& instance(std::size_t v) const { return instances_[v]; }
  [[nodiscard]] const Needs& needs(std::size_t v) const { return needs_[v]; }
  [[nodiscard]] const Needs& goals(RobotId r) const { return goals_[r]; }
  /// The number of an instance, if it is a candidate.
  [[nodiscard]] std::optional<std::uint32_t> find(const SchemaInstance& i) const {
    const auto it = ids_.find(std::make_tuple(i.robot, i.schema, i.role, i.about));
    return it == ids_.end() ? std::nullopt : std::optional<std::uint32_t>(it->second);
  }
  [[nodiscard]] RobotId robotCount() const { return n_; }

 private:
  std::uint32_t id(const SchemaInstance& i);
  /// Instances on h producing type t about q (kAny: about any robot but h).
  Ids producers(RobotId h, TypeId t, RobotId q);
  /// The send instances a receive may be linked to (spec section 3's link rule).
  Ids senders(const SchemaInstance& r);

  std::pmr::monotonic_buffer_resource arena_;  // first: it outlives everything below
  const Team& team_;
  RobotId n_;
  // The growing vectors stay on the heap (an arena would keep every old buffer); their
  // elements' lists are in the arena.
  std::vector<SchemaInstance> instances_;
  std::vector<Needs> needs_;
  std::vector<Needs> goals_;
  std::vector<std::uint32_t> pending_;
  std::optional<StopReason> stoppedBy_;
  std::pmr::map<std::tuple<RobotId, SchemaId, Role, RobotId>, std::uint32_t> ids_{&arena_};
  std::pmr::map<std::tuple<RobotId, TypeId, RobotId>, Ids> producers_{&arena_};
};

}  // namespace sbcorla::detail
