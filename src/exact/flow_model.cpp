#include "flow_model.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <tuple>

namespace sbcorla::detail {

namespace {
constexpr double kInf = 1e30;
}

FlowModel::FlowModel(const Problem& problem, const FlowSet& fs, const Termination* stop) : problem_(problem), fs_(fs) {
  const Team& team = problem.team;
  const std::size_t n = team.robotCount();
  const auto& required = problem.task.required;
  for (const SchemaInstance& i : fs.instances) {
    weight_ += team.schema(i.schema).cost;
    for (SensorId s : team.schema(i.schema).sensors) weight_ += team.sensor(s).cost;
  }
  flowCol_.assign(n, std::vector<std::vector<int>>(required.size()));
  assignedCol_.resize(n);
  for (RobotId r = 0; r < n; ++r) assignedCol_[r] = milp_.column(-weight_);
  // With several required types, flows that each meet min_success may join into a closure
  // that does not: a per-robot row bounds the sum of -log(estimate) over the union.
  const std::optional<double> logFloor = closureLogFloor(problem);
  for (RobotId r = 0; r < n; ++r) {
    if (stop && stop->checkInherited()) {
      cut_ = true;
      return;
    }
    std::vector<std::pair<int, double>> closureTerms;
    for (std::size_t k = 0; k < required.size(); ++k) {
      std::vector<std::pair<int, double>> one, covers{{assignedCol_[r], 1}};
      std::map<std::uint32_t, std::vector<std::pair<int, double>>> uses;
      std::map<RobotId, std::vector<std::pair<int, double>>> members;
      // Sensors aggregated per demand as well: the flows of a demand that need a (robot,
      // sensor), through whichever instances, sum to at most its z (through each placed node
      // alone the LP pays a sensor once for flows that each use another instance of it).
      std::map<std::pair<RobotId, SensorId>, std::vector<std::pair<int, double>>> sensorUses;
      std::map<std::tuple<RobotId, SensorId, RobotId>, std::vector<std::pair<int, double>>> helperUses;
      for (const Flow& f : fs.flows[r][k]) {
        const int c = milp_.column(0);
        ++flowCount_;
        flowCol_[r][k].push_back(c);
        one.emplace_back(c, 1);
        covers.emplace_back(c, -1);
        std::set<std::pair<RobotId, SensorId>> sensors;
        for (std::uint32_t p : f.placed) {
          uses[p].emplace_back(c, 1);
          const SchemaInstance& inst = fs.instances[fs.placed[p].instance];
          for (SensorId s : team.schema(inst.schema).sensors) sensors.insert({inst.robot, s});
        }
        for (const auto& rs : sensors) sensorUses[rs].emplace_back(c, 1);
        for (const auto& key : helperKeys(f)) helperUses[key].emplace_back(c, 1);
        for (RobotId j : f.robots) members[j].emplace_back(c, 1);
      }
      if (!one.empty()) {  // at most one flow per demand
        demandRows_.push_back(static_cast<int>(milp_.rows.size()));
        milp_.row(one, -kInf, 1);
      }
      coverRows_.push_back(static_cast<int>(milp_.rows.size()));
      milp_.row(covers, -kInf, 0);  // assigned only when every type has a flow
      if (logFloor)
        for (const auto& [p, terms] : uses)
          if (const double w = minusLogEstimate(p); w > 0) {
            const auto [yc, added] = closureCol_.try_emplace({r, p}, 0);
            if (added) {
              yc->second = milp_.column(0);
              closureTerms.emplace_back(yc->second, w);
            }
            auto row = terms;
            row.emplace_back(yc->second, -1);
            milp_.row(row, -kInf, 0);  // in r's closure when one of r's flows uses it
          }
      // Aggregated linking: the flows of one demand that use a placed node need it.
      for (auto& [p, terms] : uses) {
        const int payer = placedColumn(p);
        terms.emplace_back(payer, -1);
        payerRows_.emplace_back(static_cast<int>(milp_.rows.size()), payer);
        milp_.row(terms, -kInf, 0);
      }
      for (auto& [rs, terms] : sensorUses) {
        const int payer = sensorColumn(rs.first, rs.second);
        terms.emplace_back(payer, -1);
        payerRows_.emplace_back(static_cast<int>(milp_.rows.size()), payer);
        milp_.row(terms, -kInf, 0);
      }
      for (auto& [key, terms] : helperUses) {
        const auto [hc, added] = helperCol_.try_emplace(key, 0);
        if (added) hc->second = milp_.column(0);
        terms.emplace_back(hc->second, -1);
        milp_.row(terms, -kInf, 0);
      }
      for (auto& [j, terms] : members) {
        const auto [uc, added] = mssCol_.try_emplace({r, j}, 0);
        if (added) uc->second = milp_.column(0);
        terms.emplace_back(uc->second, -1);
        milp_.row(terms, -kInf, 0);
      }
    }
    if (!closureTerms.empty()) milp_.row(closureTerms, -kInf, *logFloor);
  }
  std::map<std::uint32_t, std::vector<std::pair<int, double>>> perInstance;
  for (const auto& [p, c] : placedCol_) perInstance[fs.placed[p].instance].emplace_back(c, 1);
  for (auto& [i, terms] : perInstance)
    if (terms.size() > 1) milp_.row(terms, -kInf, 1);  // one feeding per instance
  std::map<std::pair<RobotId, SensorId>, std::vector<std::pair<int, double>>> helperRows;
  for (const auto& [key, c] : helperCol_) {
    const auto& [from, sensor, to] = key;
    const int z = sensorCol_.at({from, sensor});
    milp_.row({{c, 1}, {z, -1}}, -kInf, 0);
    auto& terms = helperRows[{from, sensor}];
    if (terms.empty()) terms.emplace_back(z, -static_cast<double>(team.limits().maxHelp));
    terms.emplace_back(c, 1);
  }
  for (auto& [rs, terms] : helperRows) milp_.row(terms, -kInf, 0);
  std::map<RobotId, std::vector<std::pair<int, double>>> mssRows, mthRows;
  for (const auto& [key, c] : mssCol_) mssRows[key.first].emplace_back(c, 1);
  for (const auto& [key, c] : mthCol_) mthRows[key.first].emplace_back(c, 1);
  for (auto& [r, terms] : mssRows) milp_.row(terms, -kInf, team.limits().maxSubteam);
  for (auto& [j, terms] : mthRows) milp_.row(terms, -kInf, team.limits().maxHelp);
  if (!milp_.priority.empty()) milp_.priority.resize(milp_.objective.size(), 1000);
}

std::optional<double> FlowModel::closureLogFloor(const Problem& problem) {
  const auto& floor = problem.task.minSuccess;
  // The validator's tolerance: a closure counts when its product is >= floor - 1e-12.
  if (!floor || problem.task.required.size() < 2 || *floor <= 1e-12) return std::nullopt;
  return -std::log(*floor - 1e-12);
}

double FlowModel::minusLogEstimate(std::uint32_t placed) const {
  const SchemaInstance& inst = fs_.instances[fs_.placed[placed].instance];
  const double s = problem_.estimates.of(problem_.team, inst.robot, inst.schema);
  return s > 0 ? -std::log(s) : 1e6;
}

std::set<std::tuple<RobotId, SensorId, RobotId>> FlowModel::helperKeys(const Flow& f) const {
  const Team& team = problem_.team;
  std::set<std::tuple<RobotId, SensorId, RobotId>> keys;
  for (std::uint32_t p : f.placed) {
    const SchemaInstance& inst = fs_.instances[fs_.placed[p].instance];
    if (inst.role != Role::Receive) continue;
    const RobotId from = senderOf(fs_, p);
    for (std::uint32_t q : f.placed) {
      const SchemaInstance& used = fs_.instances[fs_.placed[q].instance];
      if (used.robot == from)
        for (SensorId s : team.schema(used.schema).sensors) keys.emplace(from, s, inst.robot);
    }
  }
  return keys;
}

int FlowModel::sensorColumn(RobotId robot, SensorId sensor) {
  const auto [it, added] = sensorCol_.try_emplace({robot, sensor}, 0);
  if (added) {
    it->second = milp_.column(problem_.team.sensor(sensor).cost);
    // CBC branches on sensors first: once they are fixed the flows' LP is nearly integral
    // (measured on A-5: proof in 160 s instead of 215 s side by side; D unchanged).
    if (milp_.priority.size() < milp_.objective.size()) milp_.priority.resize(milp_.objective.size(), 1000);
    milp_.priority[static_cast<std::size_t>(it->second)] = 1;
  }
  return it->second;
}

int FlowModel::placedColumn(std::uint32_t p) {
  const Team& team = problem_.team;
  const auto [it, added] = placedCol_.try_emplace(p, 0);
  if (!added) return it->second;
  const SchemaInstance& inst = fs_.instances[fs_.placed[p].instance];
  it->second = milp_.column(team.schema(inst.schema).cost);
  for (SensorId s : team.schema(inst.schema).sensors)
    milp_.row({{it->second, 1}, {sensorColumn(inst.robot, s), -1}}, -kInf, 0);  // the sensor is paid
  if (inst.role == Role::Receive) {
    const RobotId from = senderOf(fs_, p);
    const auto [lc, linkAdded] = mthCol_.try_emplace({from, inst.robot}, 0);
    if (linkAdded) lc->second = milp_.column(0);
    milp_.row({{it->second, 1}, {lc->second, -1}}, -kInf, 0);
  }
  return it->second;
}

std::vector<double> FlowModel::fairShares() const {
  std::vector<double> lambda(milp_.rows.size(), 0.0), share(milp_.objective.size(), 0.0);
  std::map<int, int> payments;
  for (const auto& [row, payer] : payerRows_) ++payments[payer];
  for (const auto& [row, payer] : payerRows_) {
    const auto i = static_cast<std::size_t>(row);
    lambda[i] = milp_.objective[static_cast<std::size_t>(payer)] / payments[payer];
    for (const auto& [c, v] : milp_.rows[i])
      if (v > 0) share[static_cast<std::size_t>(c)] += lambda[i];
  }
  for (int row : coverRows_) {
    const auto i = static_cast<std::size_t>(row);
    double cheapest = std::numeric_limits<double>::infinity();
    for (const auto& [c, v] : milp_.rows[i])
      if (v < 0) cheapest = std::min(cheapest, share[static_cast<std::size_t>(c)]);
    if (std::isfinite(cheapest)) lambda[i] = cheapest;
  }
  return lambda;
}

std::vector<int> FlowModel::forcedColumns(RobotId r, std::size_t k, std::size_t fi) const {
  const Team& team = problem_.team;
  const Flow& flow = fs_.flows[r][k][fi];
  std::set<int> cols{flowCol_[r][k][fi]};
  for (std::uint32_t p : flow.placed) {
    cols.insert(placedCol_.at(p));
    const SchemaInstance& inst = fs_.instances[fs_.placed[p].instance];
    for (SensorId s : team.schema(inst.schema).sensors) cols.insert(sensorCol_.at({inst.robot, s}));
    if (inst.role == Role::Receive) cols.insert(mthCol_.at({senderOf(fs_, p), inst.robot}));
  }
  for (RobotId j : flow.robots) cols.insert(mssCol_.at({r, j}));
  for (const auto& key : helperKeys(flow)) cols.insert(helperCol_.at(key));
  for (std::uint32_t p : flow.placed)
    if (const auto y = closureCol_.find({r, p}); y != closureCol_.end()) cols.insert(y->second);
  return {cols.begin(), cols.end()};
}

Milp FlowModel::probabilityStage(std::size_t assigned, double cost) const {
  Milp prob = milp_;
  std::vector<std::pair<int, double>> robots, paid;
  for (int c : assignedCol_) robots.emplace_back(c, 1);
  prob.row(robots, static_cast<double>(assigned), kInf);
  for (std::size_t c = 0; c < milp_.objective.size(); ++c)
    if (milp_.objective[c] > 0) paid.emplace_back(static_cast<int>(c), milp_.objective[c]);
  prob.row(paid, -kInf, cost * (1 + 1e-9) + 1e-9);
  std::fill(prob.objective.begin(), prob.objective.end(), 0.0);
  for (const auto& [p, c] : placedCol_) prob.objective[static_cast<std::size_t>(c)] = minusLogEstimate(p);
  return prob;
}

TeamSolution FlowModel::extract(const std::vector<double>& x) const {
  const Team& team = problem_.team;
  TeamSolution sol;
  std::map<std::uint32_t, std::uint32_t> nodeOf;  // placed id -> solution node
  const auto add = [&](const auto& self, std::uint32_t p) -> std::uint32_t {
    if (const auto it = nodeOf.find(p); it != nodeOf.end()) return it->second;
    const PlacedNode& pn = fs_.placed[p];
    std::vector<std::uint32_t> feeds;
    for (std::uint32_t f : pn.feeds) feeds.push_back(self(self, f));
    const SchemaInstance& inst = fs_.instances[pn.instance];
    const std::uint32_t v = sol.add(inst);
    nodeOf.emplace(p, v);
    if (inst.role == Role::Receive) {
      sol.connect(NodeRef::instance(feeds.front()), NodeRef::instance(v), team.schema(inst.schema).send);
    } else {
      const auto inputs = team.inputsOf(inst.schema, inst.role);
      for (std::size_t i = 0; i < feeds.size(); ++i)
        sol.connect(NodeRef::instance(feeds[i]), NodeRef::instance(v), inputs[i]);
    }
    return v;
  };
  const auto& required = problem_.task.required;
  for (RobotId r = 0; r < flowCol_.size(); ++r)
    for (std::size_t k = 0; k < required.size(); ++k)
      for (std::size_t f = 0; f < flowCol_[r][k].size(); ++f)
        if (x[static_cast<std::size_t>(flowCol_[r][k][f])] > 0.5)
          sol.connect(NodeRef::instance(add(add, fs_.flows[r][k][f].root)), NodeRef::goal(r), required[k]);
  return sol;
}

std::optional<std::pair<std::vector<double>, double>> FlowModel::columnsOf(
    const std::vector<std::vector<int>>& chosen) const {
  std::vector<double> x(milp_.objective.size(), 0.0);
  const auto& required = problem_.task.required;
  const std::optional<double> logFloor = closureLogFloor(problem_);
  for (RobotId r = 0; r < chosen.size(); ++r) {
    if (logFloor) {  // a robot whose flows join under the floor is not served: its flows go
      std::set<std::uint32_t> closure;
      for (std::size_t k = 0; k < required.size(); ++k)
        if (const int f = chosen[r][k]; f >= 0)
          closure.insert(fs_.flows[r][k][static_cast<std::size_t>(f)].placed.begin(),
                         fs_.flows[r][k][static_cast<std::size_t>(f)].placed.end());
      double sum = 0;
      for (std::uint32_t p : closure) sum += minusLogEstimate(p);
      if (sum > *logFloor) continue;
    }
    bool all = true;
    for (std::size_t k = 0; k < required.size(); ++k) {
      const int f = chosen[r][k];
      if (f < 0) {
        all = false;
        continue;
      }
      const Flow& flow = fs_.flows[r][k][static_cast<std::size_t>(f)];
      x[static_cast<std::size_t>(flowCol_[r][k][static_cast<std::size_t>(f)])] = 1;
      for (std::uint32_t p : flow.placed) {
        x[static_cast<std::size_t>(placedCol_.at(p))] = 1;
        if (const auto y = closureCol_.find({r, p}); y != closureCol_.end()) x[static_cast<std::size_t>(y->second)] = 1;
      }
      for (RobotId j : flow.robots) x[static_cast<std::size_t>(mssCol_.at({r, j}))] = 1;
      for (const auto& key : helperKeys(flow))
        if (const auto h = helperCol_.find(key); h != helperCol_.end()) x[static_cast<std::size_t>(h->second)] = 1;
    }
    if (all) x[static_cast<std::size_t>(assignedCol_[r])] = 1;
  }
  // Sensors and links follow from the placed nodes.
  const Team& team = problem_.team;
  for (const auto& [p, c] : placedCol_) {
    if (x[static_cast<std::size_t>(c)] < 0.5) continue;
    const SchemaInstance& inst = fs_.instances[fs_.placed[p].instance];
    for (SensorId s : team.schema(inst.schema).sensors) x[static_cast<std::size_t>(sensorCol_.at({inst.robot, s}))] = 1;
    if (inst.role == Role::Receive) {
      const RobotId from = senderOf(fs_, p);
      x[static_cast<std::size_t>(mthCol_.at({from, inst.robot}))] = 1;
    }
  }
  for (std::size_t i = 0; i < milp_.rows.size(); ++i) {
    double a = 0;
    for (const auto& [c, v] : milp_.rows[i]) a += v * x[static_cast<std::size_t>(c)];
    if (a < milp_.rowLower[i] - 1e-9 || a > milp_.rowUpper[i] + 1e-9) return std::nullopt;
  }
  double objective = 0;
  for (std::size_t c = 0; c < x.size(); ++c) objective += milp_.objective[c] * x[c];
  return std::make_pair(std::move(x), objective);
}

}  // namespace sbcorla::detail
