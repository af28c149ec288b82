#include "charged_bound.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <memory_resource>
#include <optional>
#include <tuple>

#include "milp.hpp"
#include "sbcorla/model/team_solution.hpp"
#include "sbcorla/util/memory.hpp"

namespace sbcorla::detail {

namespace {

constexpr double kInf = 1e30;
constexpr RobotId kAny = kNoId - 1;  // a goal's `other` input: about any robot but its own

/// Every instance that can be upstream of some goal, with what each needs: one list of
/// possible producers per input (a receive's single input: the sends it may be linked to),
/// following the derivation rules of the flow enumeration (flow_enumeration.cpp).
/// Millions of small nodes at 500 robots: they live in one arena, so that dropping them
/// takes milliseconds (freeing them one by one took a second past the time limit on B-500).
class Candidates {
 public:
  using Ids = std::pmr::vector<std::uint32_t>;  // instance numbers (fewer than 2^32: memory runs out first)
  using Needs = std::pmr::vector<Ids>;

  /// Stops early (complete() false) when `stop` says stop or memory is short.
  Candidates(const Problem& p, const Termination* stop) : team_(p.team), n_(static_cast<RobotId>(p.team.robotCount())) {
    constexpr std::size_t kCheckEvery = 1024;  // instances expanded between checks
    for (RobotId r = 0; r < n_; ++r) {
      // Each robot's goal producers are n instances when they are about anyone: the
      // first loop already grows as n^2, so it asks the stop too.
      if (stop && r % 64 == 0 && (stop->checkInherited() || stop->memoryPressure())) {
        stoppedBy_ = stop->memoryPressure() ? StopReason::MemoryLimit : StopReason::Cancelled;
        return;
      }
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

  [[nodiscard]] bool complete() const { return !stoppedBy_; }
  [[nodiscard]] std::optional<StopReason> stoppedBy() const { return stoppedBy_; }
  [[nodiscard]] std::size_t size() const { return instances_.size(); }
  [[nodiscard]] const SchemaInstance& instance(std::size_t v) const { return instances_[v]; }
  [[nodiscard]] const Needs& needs(std::size_t v) const { return needs_[v]; }
  [[nodiscard]] const Needs& goals(RobotId r) const { return goals_[r]; }

 private:
  std::uint32_t id(const SchemaInstance& i) {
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
  Ids producers(RobotId h, TypeId t, RobotId q) {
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
  Ids senders(const SchemaInstance& r) {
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

RobotId chargedTo(const SchemaInstance& i) { return i.role != Role::Receive && i.about != kNoId ? i.about : i.robot; }

/// Robot j's cheapest derivation, counting what is charged to it (see the header).
double robotBound(const Problem& p, const Candidates& c, RobotId j, const Termination* stop) {
  const Team& team = p.team;
  const auto charged = [&](std::size_t v) {
    const SchemaInstance& i = c.instance(v);
    double cost = chargedTo(i) == j ? team.schema(i.schema).cost : 0.0;
    if (i.robot == j)
      for (SensorId s : team.schema(i.schema).sensors) cost += team.sensor(s).cost;
    return cost;
  };
  // Instances j can have for nothing, with everything they need: they satisfy a need alone.
  std::vector<char> freeOk(c.size(), 0);
  const auto satisfied = [&](const Candidates::Ids& producers) {
    return std::any_of(producers.begin(), producers.end(), [&](std::size_t u) { return freeOk[u] != 0; });
  };
  for (bool changed = true; changed;) {
    changed = false;
    if (stop && stop->checkInherited()) return 0;  // a bound still, if a weak one
    for (std::size_t v = 0; v < c.size(); ++v) {
      if (freeOk[v] || charged(v) > 0) continue;
      const auto& needs = c.needs(v);
      if (std::all_of(needs.begin(), needs.end(), satisfied)) freeOk[v] = changed = true;
    }
  }
  // The model: the instances reachable from j's goals through needs not met for nothing.
  Milp m;
  std::map<std::size_t, int> column;
  std::map<SensorId, int> sensorColumn;
  std::vector<std::size_t> queue;
  const auto columnOf = [&](std::size_t v) {
    const auto [it, added] = column.try_emplace(v, 0);
    if (added) {
      const SchemaInstance& i = c.instance(v);
      it->second = m.column(chargedTo(i) == j ? team.schema(i.schema).cost : 0.0);
      if (i.robot == j)
        for (SensorId s : team.schema(i.schema).sensors) {
          if (team.sensor(s).cost <= 0) continue;
          const auto [z, fresh] = sensorColumn.try_emplace(s, 0);
          if (fresh) z->second = m.column(team.sensor(s).cost);
          m.row({{it->second, 1}, {z->second, -1}}, -kInf, 0);
        }
      queue.push_back(v);
    }
    return it->second;
  };
  for (const auto& goal : c.goals(j)) {
    if (goal.empty()) return std::numeric_limits<double>::infinity();
    if (satisfied(goal)) continue;
    std::vector<std::pair<int, double>> terms;
    for (std::size_t u : goal) terms.emplace_back(columnOf(u), 1);
    m.row(terms, 1, kInf);
  }
  while (!queue.empty()) {
    const std::size_t v = queue.back();
    queue.pop_back();
    const int x = column.at(v);
    for (const auto& producers : c.needs(v)) {
      if (satisfied(producers)) continue;
      std::vector<std::pair<int, double>> terms{{x, -1}};
      for (std::size_t u : producers) terms.emplace_back(columnOf(u), 1);
      m.row(terms, 0, kInf);
    }
  }
  if (m.objective.empty()) return 0;
  MilpOptions options;
  options.stop = stop;
  options.zeroHalfCuts = false;  // a bound is wanted, within the time left
  if (stop && stop->remainingSeconds()) options.seconds = *stop->remainingSeconds();
  const MilpResult r = solveMilp(m, options);
  if (r.proven) return r.found() ? r.objective : std::numeric_limits<double>::infinity();
  return std::max(0.0, r.bound);
}

class Candidates;
void fillBound(const Problem& problem, const Candidates& candidates, const Termination* stop, ChargedBound& b);

}  // namespace

std::uint64_t chargedCandidateCount(const Team& team) {
  const std::uint64_t n = team.robotCount();
  std::uint64_t count = 0;
  for (RobotId h = 0; h < team.robotCount(); ++h)
    for (SchemaId s : team.schemasOf(h)) {
      const Schema& schema = team.schema(s);
      const bool aboutEach = schema.isCommunication() ? team.isOther(schema.receive) : team.isRelational(s, Role::None);
      count += aboutEach && n > 0 ? n - 1 : 1;
    }
  return count;
}

ChargedBound chargedCostLowerBound(const Problem& problem, const Termination* stop) {
  ChargedBound b;
  {
    const Candidates candidates(problem, stop);
    if (!candidates.complete()) {
      b.complete = false;
      b.stoppedBy = candidates.stoppedBy();
      b.perRobot.assign(problem.team.robotCount(), 0.0);
      return b;
    }
    fillBound(problem, candidates, stop, b);
  }
  releaseFreedMemory();  // the candidates' maps: many small nodes the allocator would keep
  return b;
}

namespace {
void fillBound(const Problem& problem, const Candidates& candidates, const Termination* stop, ChargedBound& b) {
  for (RobotId j = 0; j < problem.team.robotCount(); ++j) {
    if (stop && stop->shouldStop(0)) {
      b.complete = false;
      b.perRobot.push_back(0);
      continue;
    }
    b.perRobot.push_back(robotBound(problem, candidates, j, stop));
    b.cost += b.perRobot.back();
  }
}
}  // namespace

}  // namespace sbcorla::detail
