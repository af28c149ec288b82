#include "sbcorla/search/potential_solution.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

namespace sbcorla {

namespace {

/// Cheapest cost of producing `type` on some robot with its own schemas, ignoring
/// subjects and help: a lower bound for what a helper spends on a demand.
std::vector<double> cheapestProduction(const Team& team) {
  const auto nTypes = team.infoTypes().size();
  std::vector<double> best(nTypes, std::numeric_limits<double>::infinity());
  for (bool changed = true; changed;) {
    changed = false;
    for (SchemaId s = 0; s < team.schemas().size(); ++s) {
      const Schema& sc = team.schema(s);
      TypeId out = sc.isCommunication() ? sc.receive : sc.output;
      double c = sc.cost;
      if (sc.isCommunication()) {
        c += sc.cost + best[sc.send];  // both ends, and what is sent
      } else {
        for (TypeId in : sc.inputs) c += best[in];
      }
      if (c < best[out] - 1e-12) best[out] = c, changed = true;
    }
  }
  return best;
}

class Enumerator {
 public:
  Enumerator(const Problem& p, const PotentialOptions& o)
      : team_(p.team),
        task_(p.task),
        options_(o),
        maxRoles_(static_cast<RoleIndex>(std::min(p.team.limits().maxSubteam, 200))),
        bound_(cheapestProduction(p.team)),
        makers_(p.team.infoTypes().size()) {
    // Per type, the schemas that output or receive it, in schema order: a need looks at
    // those only (with a schema per robot, as in application C, a scan of every schema per
    // need made the enumeration quadratic in the team's size).
    for (SchemaId sc = 0; sc < team_.schemas().size(); ++sc) {
      const Schema& schema = team_.schema(sc);
      const TypeId made = schema.isCommunication() ? schema.receive : schema.output;
      if (made < makers_.size()) makers_[made].push_back(sc);
    }
  }

  std::vector<PotentialSolution> run() {
    Partial start;
    for (TypeId t : task_.required) start.open.push_back({kGoal, t, team_.isOther(t) ? kAnyOther : kSelfRole});
    expand(start);
    std::sort(out_.begin(), out_.end(), [](const PotentialSolution& a, const PotentialSolution& b) {
      return std::tie(a.estimatedCost, a.roles) < std::tie(b.estimatedCost, b.roles);
    });
    return std::move(out_);
  }

 private:
  static constexpr std::uint16_t kGoal = 0xFFFF;
  static constexpr RoleIndex kAnyOther = 0xFE;  // an `other` goal type: about any other robot
  struct Need {
    std::uint16_t consumer;
    TypeId type;
    RoleIndex subject;
  };
  struct Partial {
    PotentialSolution sol;
    std::vector<Need> open;
  };

  RoleIndex subjectOf(const PotentialSolution& s, std::uint16_t node) const {
    const auto& n = s.nodes[node];
    const TypeId t = team_.outputOf(n.schema, n.role);
    return team_.isOther(t) ? n.about : kSelfRole;
  }

  /// Whether `to` is reachable from `from` along edges (so from -> ... -> to).
  static bool reaches(const PotentialSolution& s, std::uint16_t from, std::uint16_t to) {
    if (from == to) return true;
    std::vector<std::uint16_t> stack{from};
    std::vector<bool> seen(s.nodes.size());
    while (!stack.empty()) {
      const auto v = stack.back();
      stack.pop_back();
      for (const auto& e : s.edges)
        if (e.from == v && !seen[e.to]) {
          if (e.to == to) return true;
          seen[e.to] = true;
          stack.push_back(e.to);
        }
    }
    return false;
  }

  static void connect(PotentialSolution& s, std::uint16_t from, const Need& need) {
    if (need.consumer == kGoal)
      s.goals.push_back({from, need.type});
    else
      s.edges.push_back({from, need.consumer, need.type});
  }

  bool exists(const PotentialSolution& s, SchemaId schema, Role role, RoleIndex about) const {
    return std::any_of(s.nodes.begin(), s.nodes.end(),
                       [&](const auto& n) { return n.schema == schema && n.role == role && n.about == about; });
  }

  /// Subjects a need may take: a concrete role, or for an `other` goal any helper role.
  std::vector<RoleIndex> subjectsFor(const Partial& p, RoleIndex subject) const {
    if (subject != kAnyOther) return {subject};
    std::vector<RoleIndex> out;
    for (RoleIndex r = 1; r < p.sol.roles; ++r) out.push_back(r);
    if (p.sol.roles < maxRoles_) out.push_back(p.sol.roles);
    return out;
  }

  void expand(Partial p) {
    if (out_.size() >= options_.maxSolutions) return;
    if (p.open.empty()) return record(std::move(p.sol));
    const Need need = p.open.back();
    p.open.pop_back();
    for (RoleIndex subject : subjectsFor(p, need.subject)) {
      Partial q = p;
      q.sol.roles = std::max<RoleIndex>(q.sol.roles, static_cast<RoleIndex>(subject + 1));
      branch(q, Need{need.consumer, need.type, subject});
    }
  }

  void branch(const Partial& p, const Need& need) {
    const auto& s = p.sol;
    // (a) an existing node already produces it
    const auto count = static_cast<std::uint16_t>(s.nodes.size());  // at most max_local_nodes (<= 1000)
    for (std::uint16_t k = 0; k < count; ++k) {
      if (s.nodes[k].role == Role::Send) continue;
      if (team_.outputOf(s.nodes[k].schema, s.nodes[k].role) != need.type || subjectOf(s, k) != need.subject) continue;
      if (need.consumer != kGoal && reaches(s, need.consumer, k)) continue;
      Partial q = p;
      connect(q.sol, k, need);
      expand(std::move(q));
    }
    if (static_cast<int>(s.nodes.size()) >= options_.maxLocalNodes) return;
    for (SchemaId sc : makers_[need.type]) {
      if (team_.schema(sc).isCommunication())
        newReceive(p, need, sc);
      else
        newPlain(p, need, sc);
    }
  }

  /// Roles a new partner or sender may take: each helper role so far, or a new one.
  std::vector<RoleIndex> helperRoles(const PotentialSolution& s, RoleIndex exclude) const {
    std::vector<RoleIndex> out;
    for (RoleIndex r = 1; r < s.roles; ++r)
      if (r != exclude) out.push_back(r);
    if (s.roles < maxRoles_) out.push_back(s.roles);
    return out;
  }

  void newPlain(const Partial& p, const Need& need, SchemaId sc) {
    const Schema& schema = team_.schema(sc);
    std::vector<RoleIndex> partners;
    if (team_.isOther(schema.output))
      partners = {need.subject};
    else if (need.subject != kSelfRole)
      return;
    else if (team_.isRelational(sc, Role::None))
      partners = helperRoles(p.sol, kNoRole);
    else
      partners = {kNoRole};
    for (RoleIndex about : partners) {
      if (exists(p.sol, sc, Role::None, about)) continue;  // that is case (a)
      Partial q = p;
      if (about != kNoRole) q.sol.roles = std::max<RoleIndex>(q.sol.roles, static_cast<RoleIndex>(about + 1));
      const auto id = static_cast<std::uint16_t>(q.sol.nodes.size());
      q.sol.nodes.push_back({sc, Role::None, about});
      connect(q.sol, id, need);
      for (TypeId in : schema.inputs) q.open.push_back({id, in, team_.isOther(in) ? about : kSelfRole});
      expand(std::move(q));
    }
  }

  void newReceive(const Partial& p, const Need& need, SchemaId sc) {
    const Schema& c = team_.schema(sc);
    RoleIndex about = kNoRole;
    if (!team_.isOther(c.receive)) {
      // Information about the receiver itself: the sender must hold it as `other`.
      if (need.subject != kSelfRole || !team_.isOther(c.send)) return;
    } else {
      about = need.subject;
    }
    if (exists(p.sol, sc, Role::Receive, about)) return;
    const RoleIndex transmitted = team_.isOther(c.receive) ? about : kSelfRole;
    std::vector<RoleIndex> senders;
    if (!team_.isOther(c.send))
      senders = {transmitted};  // a sender's own information is about the sender
    else
      senders = helperRoles(p.sol, transmitted);
    for (RoleIndex sender : senders) {
      if (sender == kSelfRole) continue;
      Partial q = p;
      q.sol.roles = std::max<RoleIndex>(q.sol.roles, static_cast<RoleIndex>(sender + 1));
      const auto id = static_cast<std::uint16_t>(q.sol.nodes.size());
      q.sol.nodes.push_back({sc, Role::Receive, about});
      connect(q.sol, id, need);
      q.sol.demands.push_back({id, sender, transmitted});
      expand(std::move(q));
    }
  }

  /// A node whose ancestors already produce its own output (same type, same subject) is a
  /// detour: feeding its consumers from that ancestor is valid and never dearer.
  bool redundant(const PotentialSolution& s) const {
    const auto count = static_cast<std::uint16_t>(s.nodes.size());  // at most max_local_nodes (<= 1000)
    for (std::uint16_t k = 0; k < count; ++k) {
      if (s.nodes[k].role == Role::Send) continue;
      const TypeId t = team_.outputOf(s.nodes[k].schema, s.nodes[k].role);
      const RoleIndex subject = subjectOf(s, k);
      std::vector<std::uint16_t> stack{k};
      std::vector<bool> seen(s.nodes.size(), false);
      while (!stack.empty()) {
        const auto v = stack.back();
        stack.pop_back();
        for (const auto& e : s.edges) {
          if (e.to != v || seen[e.from]) continue;
          seen[e.from] = true;
          if (team_.outputOf(s.nodes[e.from].schema, s.nodes[e.from].role) == t && subjectOf(s, e.from) == subject)
            return true;
          stack.push_back(e.from);
        }
      }
    }
    return false;
  }

  void record(PotentialSolution s) {
    if (redundant(s)) return;
    // Canonical key, for removing the same structure reached in another order.
    std::string key;
    std::vector<std::tuple<SchemaId, Role, RoleIndex>> nodes;
    for (const auto& n : s.nodes) nodes.emplace_back(n.schema, n.role, n.about);
    auto sortedNodes = nodes;
    std::sort(sortedNodes.begin(), sortedNodes.end());
    for (const auto& [sc, role, about] : sortedNodes)
      key += fmt::format("{}/{}/{};", sc, static_cast<int>(role), about);
    for (const auto& d : s.demands) {
      const auto& n = s.nodes[d.receiveNode];
      key += fmt::format("d{}/{}/{}/{};", n.schema, n.about, d.sender, d.subject);
    }
    std::vector<std::string> edges;
    for (const auto& e : s.edges) {
      const auto& a = s.nodes[e.from];
      const auto& b = s.nodes[e.to];
      edges.push_back(fmt::format("{}/{}/{}>{}/{}/{}:{}", a.schema, static_cast<int>(a.role), a.about, b.schema,
                                  static_cast<int>(b.role), b.about, e.info));
    }
    for (const auto& g : s.goals)
      edges.push_back(fmt::format("g{}/{}:{}", s.nodes[g.node].schema, s.nodes[g.node].about, g.info));
    std::sort(edges.begin(), edges.end());
    for (const auto& e : edges) key += e + ";";
    if (!seen_.insert(key).second) return;

    std::set<SensorId> sensors;
    std::set<SchemaId> schemas;
    for (const auto& n : s.nodes) {
      const Schema& sc = team_.schema(n.schema);
      s.localCost += sc.cost;
      sensors.insert(sc.sensors.begin(), sc.sensors.end());
      schemas.insert(n.schema);
    }
    for (SensorId x : sensors) s.localCost += team_.sensor(x).cost;
    s.estimatedCost = s.localCost;
    for (const auto& d : s.demands) {
      const Schema& c = team_.schema(s.nodes[d.receiveNode].schema);
      s.estimatedCost += c.cost + bound_[c.send];
    }
    s.localSchemas.assign(schemas.begin(), schemas.end());
    out_.push_back(std::move(s));
  }

  const Team& team_;
  const Task& task_;
  PotentialOptions options_;
  RoleIndex maxRoles_;
  std::vector<double> bound_;
  std::vector<std::vector<SchemaId>> makers_;  ///< per type: the schemas that output or receive it
  std::vector<PotentialSolution> out_;
  std::set<std::string> seen_;
};

std::string roleName(RoleIndex r) { return r == kSelfRole ? "self" : "h" + std::to_string(r); }

}  // namespace

std::vector<PotentialSolution> enumeratePotentialSolutions(const Problem& problem, const PotentialOptions& options) {
  return Enumerator(problem, options).run();
}

std::vector<std::uint32_t> potentialSolutionsFor(const Team& team, RobotId robot,
                                                 const std::vector<PotentialSolution>& all) {
  std::vector<std::uint32_t> out;
  const auto mine = team.schemasOf(robot);
  for (std::uint32_t i = 0; i < all.size(); ++i)
    if (std::includes(mine.begin(), mine.end(), all[i].localSchemas.begin(), all[i].localSchemas.end()))
      out.push_back(i);
  return out;
}

std::vector<std::vector<std::uint32_t>> potentialSolutionsByRobot(const Team& team,
                                                                  const std::vector<PotentialSolution>& all) {
  const std::size_t schemas = team.schemas().size();
  std::vector<std::size_t> holders(schemas, 0);
  for (RobotId r = 0; r < team.robotCount(); ++r)
    for (SchemaId s : team.schemasOf(r)) ++holders[s];
  // Each potential solution under its rarest local schema; those with none suit everyone.
  std::vector<std::vector<std::uint32_t>> byKey(schemas);
  std::vector<std::uint32_t> everyone;
  for (std::uint32_t i = 0; i < all.size(); ++i) {
    const auto& local = all[i].localSchemas;
    if (local.empty()) {
      everyone.push_back(i);
      continue;
    }
    const SchemaId key =
        *std::min_element(local.begin(), local.end(), [&](SchemaId a, SchemaId b) { return holders[a] < holders[b]; });
    byKey[key].push_back(i);
  }
  std::vector<std::vector<std::uint32_t>> out(team.robotCount());
  std::map<std::vector<SchemaId>, RobotId> bySchemas;  // robots with one schema set share a list
  for (RobotId r = 0; r < team.robotCount(); ++r) {
    const auto mine = team.schemasOf(r);
    const auto [it, fresh] = bySchemas.try_emplace(std::vector<SchemaId>(mine.begin(), mine.end()), r);
    if (!fresh) {
      out[r] = out[it->second];
      continue;
    }
    std::vector<std::uint32_t>& list = out[r];
    list = everyone;
    for (SchemaId s : mine)
      for (std::uint32_t i : byKey[s])
        if (std::includes(mine.begin(), mine.end(), all[i].localSchemas.begin(), all[i].localSchemas.end()))
          list.push_back(i);
    std::sort(list.begin(), list.end());  // in the order of `all`
  }
  return out;
}

std::string PotentialSolution::describe(const Team& team) const {
  std::string out;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto& n = nodes[i];
    if (!out.empty()) out += " & ";
    out += team.schema(n.schema).name;
    if (n.about != kNoRole) out += "(about " + roleName(n.about) + ")";
    for (const auto& d : demands)
      if (d.receiveNode == i) {
        const Schema& c = team.schema(n.schema);
        out += fmt::format("<-[{} sends {} about {}]", roleName(d.sender), team.infoType(c.send).name,
                           roleName(d.subject));
      }
  }
  return out;
}

}  // namespace sbcorla
