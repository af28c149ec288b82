#include "charged_robot_model.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "milp.hpp"

namespace sbcorla::detail {

namespace {

constexpr double kInf = 1e30;
/// Rounds of cycle rows at most: each round cuts off the solution before it (with its images
/// through other robots); on A at 100 robots six rounds reach the acyclic minimum of every
/// orbit (4), and the value of the last round is a bound in any case.
constexpr int kMaxCutRounds = 6;
constexpr std::size_t kMaxCutsPerRound = 256;

RobotId chargedTo(const Team& team, const SchemaInstance& i, const ChargeRule& rule) {
  if (!rule.outputSubject) return i.role != Role::Receive && i.about != kNoId ? i.about : i.robot;
  const Schema& s = team.schema(i.schema);
  const TypeId out = i.role == Role::Send ? s.send : (i.role == Role::Receive ? s.receive : s.output);
  return team.isOther(out) ? i.about : i.robot;
}

/// The MILP of one robot's least charge and the rows that forbid cycles in it.
class RobotModel {
 public:
  RobotModel(const Problem& p, const ChargeCandidates& c, RobotId j, const ChargeRule& rule,
             std::span<const double> linkPrice, const Termination* stop)
      : team_(p.team),
        c_(c),
        j_(j),
        rule_(rule),
        price_(linkPrice),
        stop_(stop),
        links_(rule.splitSends || !linkPrice.empty()),
        free_(c.size(), 0) {}

  RobotMinimum solve(bool acyclic) {
    RobotMinimum out;
    if (!build()) {
      out.value = std::numeric_limits<double>::infinity();
      out.proven = true;
      return out;
    }
    if (m_.objective.empty()) {  // every goal met for nothing
      out.proven = true;
      return out;
    }
    MilpOptions options;
    options.stop = stop_;
    options.zeroHalfCuts = false;  // a bound is wanted, within the time left
    for (int round = 0;; ++round) {
      if (stop_ && stop_->remainingSeconds()) options.seconds = *stop_->remainingSeconds();
      const MilpResult r = solveMilp(m_, options);
      if (!r.proven) {
        out.value = std::max(out.value, std::max(0.0, r.bound));
        return out;
      }
      if (!r.found()) {
        out.value = std::numeric_limits<double>::infinity();
        out.proven = true;
        return out;
      }
      out.value = std::max(out.value, r.objective);  // the rows only ever raise it
      const std::size_t added = acyclic ? addCycleRows(r.values) : 0;
      out.cycleCuts += static_cast<int>(added);
      if (added == 0) {
        out.proven = true;
        out.senders = senders(r.values);
        return out;
      }
      if (round + 1 >= kMaxCutRounds || (stop_ && stop_->checkInherited())) return out;
    }
  }

 private:
  [[nodiscard]] bool splitSend(const SchemaInstance& i) const {
    return rule_.splitSends && i.role == Role::Send && i.about == kNoId;
  }
  [[nodiscard]] double charge(std::size_t v) const {
    const SchemaInstance& i = c_.instance(v);
    return chargedTo(team_, i, rule_) == j_ && !splitSend(i) ? team_.schema(i.schema).cost : 0.0;
  }
  /// A receive of j's whose link has a cost: never free, its link is chosen in the model.
  [[nodiscard]] bool linkedReceive(std::size_t v) const {
    const SchemaInstance& i = c_.instance(v);
    return links_ && i.robot == j_ && i.role == Role::Receive;
  }
  [[nodiscard]] double linkCost(std::size_t send) const {
    const SchemaInstance& i = c_.instance(send);
    return splitSend(i) ? team_.schema(i.schema).cost / team_.limits().maxHelp : 0.0;
  }
  [[nodiscard]] bool satisfied(const ChargeCandidates::Ids& producers) const {
    return std::any_of(producers.begin(), producers.end(), [&](std::size_t u) { return free_[u] != 0; });
  }
  [[nodiscard]] double sensorCost(std::size_t v) const {
    const SchemaInstance& i = c_.instance(v);
    double cost = 0;
    if (i.robot == j_)
      for (SensorId s : team_.schema(i.schema).sensors) cost += team_.sensor(s).cost;
    return cost;
  }

  /// Instances j can have for nothing, with everything they need: they meet a need alone.
  void findFree() {
    for (bool changed = true; changed;) {
      changed = false;
      if (stop_ && stop_->checkInherited()) return;  // fewer free instances: a weaker bound still
      for (std::size_t v = 0; v < c_.size(); ++v) {
        if (free_[v] || charge(v) > 0 || sensorCost(v) > 0 || linkedReceive(v)) continue;
        const auto& needs = c_.needs(v);
        if (std::all_of(needs.begin(), needs.end(), [&](const auto& n) { return satisfied(n); }))
          free_[v] = changed = true;
      }
    }
  }

  int columnOf(std::size_t v) {
    const auto [it, added] = column_.try_emplace(v, 0);
    if (!added) return it->second;
    const SchemaInstance& i = c_.instance(v);
    it->second = m_.column(charge(v));
    if (i.robot == j_)
      for (SensorId s : team_.schema(i.schema).sensors) {
        if (team_.sensor(s).cost <= 0) continue;
        const auto [z, fresh] = sensorColumn_.try_emplace(s, 0);
        if (fresh) z->second = m_.column(team_.sensor(s).cost);
        m_.row({{it->second, 1}, {z->second, -1}}, -kInf, 0);
      }
    queue_.push_back(v);
    return it->second;
  }

  /// The link of a receive of j's: one column per sender, and the sender robot's price.
  void linkRows(std::size_t v, int x) {
    std::vector<std::pair<int, double>> feed{{x, -1}};
    for (std::size_t u : c_.needs(v).front()) {
      const int l = m_.column(linkCost(u));
      m_.row({{l, 1}, {columnOf(u), -1}}, -kInf, 0);
      feed.emplace_back(l, 1);
      const RobotId s = c_.instance(u).robot;
      linkColumns_[v].emplace_back(l, u);
      if (s < price_.size() && price_[s] > 0) {
        const auto [y, fresh] = priceColumn_.try_emplace(s, 0);
        if (fresh) y->second = m_.column(price_[s]);
        m_.row({{y->second, 1}, {l, -1}}, 0, kInf);
      }
    }
    m_.row(feed, 0, kInf);
  }

  /// False when j cannot be served at all.
  bool build() {
    findFree();
    for (const auto& goal : c_.goals(j_)) {
      if (goal.empty()) return false;
      if (satisfied(goal)) continue;
      std::vector<std::pair<int, double>> terms;
      for (std::size_t u : goal) terms.emplace_back(columnOf(u), 1);
      m_.row(terms, 1, kInf);
    }
    expand();
    return true;
  }

  /// The rows of every column not yet expanded: its inputs, or its link.
  void expand() {
    while (!queue_.empty()) {
      const std::size_t v = queue_.back();
      queue_.pop_back();
      const int x = column_.at(v);
      if (linkedReceive(v)) {
        linkRows(v, x);
        continue;
      }
      for (const auto& producers : c_.needs(v)) {
        if (satisfied(producers)) continue;
        std::vector<std::pair<int, double>> terms{{x, -1}};
        for (std::size_t u : producers) terms.emplace_back(columnOf(u), 1);
        m_.row(terms, 0, kInf);
      }
    }
  }

  /// Rows against the chosen instances that no order of the chosen ones derives (they
  /// support one another): for such a set C and each w in C, some member of C must have its
  /// input from outside C, which holds in every acyclic derivation (its first member of C).
  std::size_t addCycleRows(const std::vector<double>& values) {
    const auto chosen = [&](std::size_t v) {
      const auto it = column_.find(v);
      return it != column_.end() && values[static_cast<std::size_t>(it->second)] > 0.5;
    };
    std::vector<std::size_t> picked;
    for (const auto& [v, col] : column_)
      if (values[static_cast<std::size_t>(col)] > 0.5) picked.push_back(v);
    std::set<std::size_t> derived;
    // The first input of v not yet met by a free or derived instance (-1: all met); for a
    // receive of j's, by the sender of a chosen link.
    const auto unmet = [&](std::size_t v) -> int {
      const auto ok = [&](std::size_t u) { return free_[u] || (chosen(u) && derived.count(u)); };
      if (linkedReceive(v)) {
        for (const auto& [l, u] : linksOf(v))
          if (values[static_cast<std::size_t>(l)] > 0.5 && ok(u)) return -1;
        return 0;
      }
      const auto& needs = c_.needs(v);
      for (std::size_t k = 0; k < needs.size(); ++k)
        if (!std::any_of(needs[k].begin(), needs[k].end(), ok)) return static_cast<int>(k);
      return -1;
    };
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t v : picked)
        if (!derived.count(v) && unmet(v) < 0) derived.insert(v), changed = true;
    }
    // C: the chosen instances that goals without a derived producer lean on, through the
    // inputs left unmet (all their chosen producers, which are underived too). Chosen
    // instances that no goal leans on are left alone: the derived ones serve the goals.
    std::vector<std::size_t> cycle;
    std::vector<int> need;
    std::set<std::size_t> inCycle;
    const auto lean = [&](const ChargeCandidates::Ids& producers) {
      for (std::size_t u : producers)
        if (chosen(u) && !derived.count(u) && inCycle.insert(u).second) cycle.push_back(u);
    };
    for (const auto& goal : c_.goals(j_))
      if (!satisfied(goal) && std::none_of(goal.begin(), goal.end(), [&](std::size_t u) { return derived.count(u); }))
        lean(goal);
    for (std::size_t k = 0; k < cycle.size(); ++k) {
      const std::size_t v = cycle[k];
      need.push_back(unmet(v));
      if (linkedReceive(v)) {
        for (const auto& [l, u] : linksOf(v))
          if (values[static_cast<std::size_t>(l)] > 0.5 && !derived.count(u) && inCycle.insert(u).second)
            cycle.push_back(u);
      } else {
        lean(c_.needs(v)[static_cast<std::size_t>(need.back())]);
      }
    }
    if (cycle.empty()) return 0;
    std::size_t added = addCut(cycle, need);
    // The same cycle through other robots would come next (application A: a position relayed
    // back through any teammate): its images, each robot of it replaced by another, are cut too.
    std::set<RobotId> involved;
    for (std::size_t v : cycle) {
      const SchemaInstance& i = c_.instance(v);
      for (RobotId r : {i.robot, i.about})
        if (r != j_ && r != kNoId) involved.insert(r);
    }
    for (RobotId from : involved)
      for (RobotId to = 0; to < c_.robotCount() && added < kMaxCutsPerRound; ++to) {
        if (to == j_ || involved.count(to)) continue;
        std::vector<std::size_t> image;
        for (std::size_t v : cycle) {
          SchemaInstance i = c_.instance(v);
          if (i.robot == from) i.robot = to;
          if (i.about == from) i.about = to;
          const auto id = c_.find(i);
          if (!id) break;
          image.push_back(*id);
        }
        if (image.size() == cycle.size()) added += addCut(image, need);
      }
    return added;
  }

  /// For a set C of instances, each with the input `need` it is to meet: one row per w in C,
  /// x_w <= the producers of those inputs from outside C (valid for any C: in an acyclic
  /// derivation, the first member of C meets its inputs from outside C).
  std::size_t addCut(const std::vector<std::size_t>& set, const std::vector<int>& need) {
    for (std::size_t v : set) columnOf(v);
    expand();
    const std::set<std::size_t> inSet(set.begin(), set.end());
    std::map<int, double> outside;
    for (std::size_t k = 0; k < set.size(); ++k) {
      const std::size_t v = set[k];
      if (linkedReceive(v)) {
        for (const auto& [l, u] : linksOf(v))
          if (!inSet.count(u)) outside[l] = 1;
        continue;
      }
      const auto& producers = c_.needs(v)[static_cast<std::size_t>(need[k])];
      if (satisfied(producers)) return 0;  // met for nothing: no cycle through it
      for (std::size_t u : producers)
        if (!inSet.count(u)) outside[columnOf(u)] = 1;
    }
    std::size_t added = 0;
    for (std::size_t w : set) {
      std::vector<std::pair<int, double>> terms(outside.begin(), outside.end());
      terms.emplace_back(column_.at(w), -1);
      m_.row(terms, 0, kInf);
      ++added;
    }
    expand();  // producers met for the first time need their own rows
    return added;
  }

  /// The (link column, send) pairs of a linked receive (none: no sender can feed it).
  [[nodiscard]] const std::vector<std::pair<int, std::size_t>>& linksOf(std::size_t v) const {
    static const std::vector<std::pair<int, std::size_t>> none;
    const auto it = linkColumns_.find(v);
    return it == linkColumns_.end() ? none : it->second;
  }

  [[nodiscard]] std::vector<RobotId> senders(const std::vector<double>& values) const {
    std::set<RobotId> out;
    for (const auto& [v, cols] : linkColumns_)
      for (const auto& [l, u] : cols)
        if (values[static_cast<std::size_t>(l)] > 0.5) out.insert(c_.instance(u).robot);
    return {out.begin(), out.end()};
  }

  const Team& team_;
  const ChargeCandidates& c_;
  const RobotId j_;
  const ChargeRule rule_;
  const std::span<const double> price_;
  const Termination* stop_;
  const bool links_;
  std::vector<char> free_;
  Milp m_;
  std::map<std::size_t, int> column_;
  std::map<SensorId, int> sensorColumn_;
  std::map<RobotId, int> priceColumn_;
  std::map<std::size_t, std::vector<std::pair<int, std::size_t>>> linkColumns_;  // receive -> (link, send)
  std::vector<std::size_t> queue_;
};

}  // namespace

RobotMinimum chargedRobotMinimum(const Problem& problem, const ChargeCandidates& candidates, RobotId j,
                                 const ChargeRule& rule, std::span<const double> linkPrice, bool acyclic,
                                 const Termination* stop) {
  return RobotModel(problem, candidates, j, rule, linkPrice, stop).solve(acyclic);
}

}  // namespace sbcorla::detail
