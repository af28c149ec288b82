#include "flow_rounding.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

namespace sbcorla::detail {

namespace {

/// What the flows chosen so far hold: the placed node of each instance, each sender's
/// receivers and each robot's sub-team.
class Chosen {
 public:
  Chosen(const Problem& p, const FlowSet& fs) : team_(p.team), fs_(fs), subteam_(p.team.robotCount()) {}

  [[nodiscard]] bool fits(RobotId r, const Flow& f) const {
    std::map<RobotId, std::set<RobotId>> added;
    for (std::uint32_t pid : f.placed) {
      const PlacedNode& pn = fs_.placed[pid];
      if (const auto it = node_.find(pn.instance); it != node_.end() && it->second != pid) return false;
      const SchemaInstance& inst = fs_.instances[pn.instance];
      if (inst.role != Role::Receive) continue;
      const RobotId from = senderOf(fs_, pid);
      const auto known = receivers_.find(from);
      if (known != receivers_.end() && known->second.count(inst.robot)) continue;
      auto& extra = added[from];
      extra.insert(inst.robot);
      const std::size_t before = known == receivers_.end() ? 0 : known->second.size();
      if (before + extra.size() > static_cast<std::size_t>(team_.limits().maxHelp)) return false;
    }
    std::set<RobotId> members = subteam_[r];
    members.insert(f.robots.begin(), f.robots.end());
    return members.size() <= static_cast<std::size_t>(team_.limits().maxSubteam);
  }

  void take(RobotId r, const Flow& f) {
    for (std::uint32_t pid : f.placed) {
      const PlacedNode& pn = fs_.placed[pid];
      node_.emplace(pn.instance, pid);
      const SchemaInstance& inst = fs_.instances[pn.instance];
      if (inst.role == Role::Receive) receivers_[senderOf(fs_, pid)].insert(inst.robot);
    }
    subteam_[r].insert(f.robots.begin(), f.robots.end());
    for (std::uint32_t pid : f.placed) {
      const SchemaInstance& inst = fs_.instances[fs_.placed[pid].instance];
      for (SensorId s : team_.schema(inst.schema).sensors) sensors_.emplace(inst.robot, s);
    }
  }

  /// What taking f would add to the cost: its instances not held yet, and their sensors
  /// not paid yet.
  [[nodiscard]] double marginalCost(const Flow& f) const {
    double cost = 0;
    std::set<std::pair<RobotId, SensorId>> paid;
    for (std::uint32_t pid : f.placed) {
      const std::uint32_t instance = fs_.placed[pid].instance;
      if (node_.count(instance)) continue;
      const SchemaInstance& inst = fs_.instances[instance];
      const Schema& schema = team_.schema(inst.schema);
      cost += schema.cost;
      for (SensorId s : schema.sensors)
        if (!sensors_.count({inst.robot, s}) && paid.emplace(inst.robot, s).second) cost += team_.sensor(s).cost;
    }
    return cost;
  }

 private:
  const Team& team_;
  const FlowSet& fs_;
  std::unordered_map<std::uint32_t, std::uint32_t> node_;
  std::map<RobotId, std::set<RobotId>> receivers_;
  std::vector<std::set<RobotId>> subteam_;
  std::set<std::pair<RobotId, SensorId>> sensors_;
};

}  // namespace

std::vector<std::vector<int>> roundFlows(const Problem& problem, const FlowSet& fs, const FlowModel& model,
                                         const std::vector<double>& trust, const std::vector<double>& tieBreak,
                                         Rounding mode) {
  const std::size_t n = problem.team.robotCount(), types = problem.task.required.size();
  struct Demand {
    RobotId robot;
    std::size_t type;
    std::vector<std::size_t> order;  // its flows, most trusted first
  };
  const auto column = [&](RobotId r, std::size_t k, std::size_t f) {
    return static_cast<std::size_t>(model.flowColumn(r, k, f));
  };
  std::vector<Demand> demands;
  for (RobotId r = 0; r < n; ++r)
    for (std::size_t k = 0; k < types; ++k) {
      Demand d{r, k, std::vector<std::size_t>(fs.flows[r][k].size())};
      std::iota(d.order.begin(), d.order.end(), std::size_t{0});
      std::stable_sort(d.order.begin(), d.order.end(), [&](std::size_t a, std::size_t b) {
        const std::size_t ca = column(r, k, a), cb = column(r, k, b);
        if (trust[ca] != trust[cb]) return trust[ca] > trust[cb];
        return tieBreak[ca] < tieBreak[cb];
      });
      demands.push_back(std::move(d));
    }
  // The demands whose best flow is trusted most choose first.
  const auto top = [&](const Demand& d) {
    return d.order.empty() ? -1.0 : trust[column(d.robot, d.type, d.order.front())];
  };
  std::stable_sort(demands.begin(), demands.end(), [&](const Demand& a, const Demand& b) { return top(a) > top(b); });
  std::vector<std::vector<int>> chosen(n, std::vector<int>(types, -1));
  Chosen state(problem, fs);
  for (const Demand& d : demands) {
    int pick = -1;
    double pickCost = std::numeric_limits<double>::infinity();
    for (std::size_t f : d.order) {
      const Flow& flow = fs.flows[d.robot][d.type][f];
      if (!state.fits(d.robot, flow)) continue;
      if (mode == Rounding::MostTrusted) {
        pick = static_cast<int>(f);
        break;
      }
      // Cheapest at the margin; among equals, the most trusted (the order).
      if (const double cost = state.marginalCost(flow); cost < pickCost - 1e-12) {
        pickCost = cost;
        pick = static_cast<int>(f);
      }
    }
    if (pick < 0) continue;
    state.take(d.robot, fs.flows[d.robot][d.type][static_cast<std::size_t>(pick)]);
    chosen[d.robot][d.type] = pick;
  }
  for (auto& perType : chosen)  // a robot without every type is not assigned: its flows would only cost
    if (std::find(perType.begin(), perType.end(), -1) != perType.end()) std::fill(perType.begin(), perType.end(), -1);
  return chosen;
}

}  // namespace sbcorla::detail
