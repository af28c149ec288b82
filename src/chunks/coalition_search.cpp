#include "sbcorla/chunks/coalition_search.hpp"

#include <algorithm>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include <fmt/format.h>

#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/coalition_roles.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/search/incumbent.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla {

const ParamTable<Eca3Params>& eca3ParamTable() {
  static const ParamTable<Eca3Params> table = [] {
    ParamTable<Eca3Params> t("eca3");
    t.add("orderings", SBCORLA_FIELD(orderings), anyValue<std::uint64_t>(),
          "template orders packed (0: until the time limit; without one, 4096)");
    t.add("seed", SBCORLA_FIELD(seed), anyValue<std::uint64_t>(), "random seed of the perturbed orders");
    t.add("ca_trials", SBCORLA_FIELD(caTrials), atLeast<std::uint64_t>(1),
          "CA orderings for the robots a packing leaves", "ca trials");
    return t;
  }();
  return table;
}

void Eca3Params::validate() const { eca3ParamTable().check(*this); }

CoalitionSearchSolver::CoalitionSearchSolver(Eca3Params params, std::shared_ptr<const LearnedStore> store)
    : params_(params), store_(std::move(store)) {
  params_.validate();
}

CoalitionSearchSolver::CoalitionSearchSolver(Eca3Params params, std::vector<CoalitionTemplate> templates)
    : params_(params), templates_(std::move(templates)) {
  params_.validate();
}

std::string CoalitionSearchSolver::summary(const SolveResult& r) const {
  const auto& x = r.stats.extra;
  return fmt::format(
      "first solution {}, {} packings in {:.4f} s ({}); {} relevant templates of {}; best from {}: {} robots served "
      "by templates",
      firstSolutionText(r.stats), x.value("packings", 0), r.stats.elapsedSeconds, stopReasonName(r.stats.stoppedBy),
      x.value("templates_relevant", 0), x.value("templates_offered", 0), x.value("best_from", std::string("none")),
      x.value("template_assigned", 0));
}

namespace {

/// Packings when `orderings` is 0 and the run has no time limit.
constexpr std::uint64_t kUnlimitedOrderings = 4096;

/// A template as this team can use it: the team's robot types that can play each role (the
/// template's own type first); schema and type ids once its body is read.
struct Usable {
  const CoalitionTemplate* t = nullptr;  // null until first laid, for a template read from the store
  std::int64_t row = -1;                 // the store's id of a template read from it
  double order = 0;                      // then cost and row id: the store's order; else the index
  std::size_t served = 0;                // roles served
  std::vector<ChunkRole> servedRoles;    // ascending
  std::vector<SchemaId> schemas;         // per node, once resolved
  std::vector<TypeId> edgeInfo, goalInfo;
  std::vector<std::vector<std::size_t>> playedBy;  // per role: indexes into the team's types
  double perServed = 0;
  bool checked = false;  // instantiated once and found valid on this team (limits included)
  bool dropped = false;  // found invalid on this team
};

/// The team's robot types (indexes) that can play a role needing the schemas of a capability
/// signature ("a,b,c"; "" needs nothing), computed once per signature: the roles of hundreds
/// of templates need few distinct sets. Empty when a schema is unknown to the team.
class RolePlayers {
 public:
  RolePlayers(const Team& team, const std::vector<RobotId>& representative)
      : team_(team), representative_(representative) {}
  const std::vector<std::size_t>& operator()(std::string_view signature) {
    auto it = cache_.find(signature);
    if (it != cache_.end()) return it->second;
    std::vector<std::size_t> types;
    std::vector<SchemaId> needs;
    bool known = true;
    for (std::size_t at = 0; known && !signature.empty() && at <= signature.size();) {
      const std::size_t comma = std::min(signature.find(',', at), signature.size());
      const auto id = team_.findSchema(signature.substr(at, comma - at));
      known = id.has_value();
      if (known) needs.push_back(*id);
      at = comma + 1;
    }
    if (known)  // one robot per type: robots of a type have the same schemas
      for (std::size_t ti = 0; ti < representative_.size(); ++ti)
        if (std::all_of(needs.begin(), needs.end(),
                        [&](SchemaId s) { return team_.hasSchema(representative_[ti], s); }))
          types.push_back(ti);
    return cache_.emplace(std::string(signature), std::move(types)).first->second;
  }

 private:
  const Team& team_;
  const std::vector<RobotId>& representative_;
  std::map<std::string, std::vector<std::size_t>, std::less<>> cache_;
};

/// The template of a candidate, from its roles' needs and robot types alone (the body is read
/// when first laid); nullopt when it serves nobody or some role has no player in the team.
std::optional<Usable> usable(const Team& team, const CoalitionCandidate& c, RolePlayers& players) {
  if (c.served == 0) return std::nullopt;
  Usable u;
  std::vector<std::string_view> own;  // the template's robot types, by role
  for (std::size_t at = 0; at <= c.types.size();) {
    const std::size_t end = std::min(c.types.find(' ', at), c.types.size());
    own.push_back(c.types.substr(at, end - at));
    at = end + 1;
  }
  const auto& types = team.robotTypes();
  for (std::size_t at = 0, role = 0; at <= c.roles.size(); ++role) {
    const std::size_t end = std::min(c.roles.find(';', at), c.roles.size());
    std::string_view signature = c.roles.substr(at, end - at);
    at = end + 1;
    if (!signature.empty() && signature.front() == '*') {
      signature.remove_prefix(1);
      u.servedRoles.push_back(static_cast<ChunkRole>(role));
    }
    auto played = players(signature);
    if (played.empty()) return std::nullopt;
    if (role < own.size()) {
      const auto mine = static_cast<std::size_t>(std::find(types.begin(), types.end(), own[role]) - types.begin());
      const auto first = std::find(played.begin(), played.end(), mine);
      if (first != played.end()) std::rotate(played.begin(), first, first + 1);
    }
    u.playedBy.push_back(std::move(played));
  }
  u.served = c.served;
  u.perServed = c.cost / static_cast<double>(c.served);
  return u;
}

/// Resolves the schema and type ids of the template's body; false when the team lacks one.
bool resolve(const Team& team, Usable& u) {
  const CoalitionTemplate& t = *u.t;
  for (const ChunkNode& n : t.graph.nodes) {
    const auto id = team.findSchema(n.schema);
    if (!id) return false;
    u.schemas.push_back(*id);
  }
  for (const ChunkEdge& e : t.graph.edges) {
    const auto type = team.findInfoType(e.info);
    if (!type) return false;
    u.edgeInfo.push_back(*type);
  }
  for (const CoalitionGoal& g : t.goals) {
    const auto type = team.findInfoType(g.info);
    if (!type) return false;
    u.goalInfo.push_back(*type);
  }
  return true;
}

/// Appends the template's instances, edges and goals with roles bound to `robots`.
void layOnto(TeamSolution& s, const Usable& u, const std::vector<RobotId>& robots) {
  const auto base = static_cast<std::uint32_t>(s.nodes.size());
  for (std::size_t n = 0; n < u.schemas.size(); ++n) {
    const ChunkNode& node = u.t->graph.nodes[n];  // the template is parsed by then
    s.add({robots[node.robot], u.schemas[n], node.role, node.about == kChunkNoRole ? kNoId : robots[node.about]});
  }
  for (std::size_t e = 0; e < u.edgeInfo.size(); ++e) {
    const ChunkEdge& edge = u.t->graph.edges[e];
    s.connect(NodeRef::instance(base + edge.from), NodeRef::instance(base + edge.to), u.edgeInfo[e]);
  }
  for (std::size_t g = 0; g < u.goalInfo.size(); ++g) {
    const CoalitionGoal& goal = u.t->goals[g];
    s.connect(NodeRef::instance(base + goal.node), NodeRef::goal(robots[goal.robot]), u.goalInfo[g]);
  }
}

/// Robots not yet in a template, by robot type: each list descending, so its back is the
/// type's free robot with the lowest id. A robot taken out of turn is only marked (found
/// and erased, it made a packing of ten thousand robots quadratic) and leaves its list
/// when it reaches the back.
class FreeRobots {
 public:
  FreeRobots(const Team& team, const std::vector<std::size_t>& typeOf)
      : byType_(team.robotTypes().size()),
        free_(team.robotCount(), 1),
        listed_(team.robotCount(), 1),
        count_(team.robotTypes().size(), 0),
        typeOf_(typeOf) {
    for (auto r = static_cast<RobotId>(team.robotCount()); r-- > 0;)
      byType_[typeOf[r]].push_back(r), ++count_[typeOf[r]];
  }
  /// Distinct free robots for the roles, `robot` (free, of type `type`) in role `role`, the
  /// others of the role's own type when one is free, else of the capable type with the most
  /// free robots; nullopt, with nothing taken, when some role finds none.
  std::optional<std::vector<RobotId>> take(const Usable& u, std::size_t role, RobotId robot, std::size_t type) {
    mark(robot, type);
    std::vector<RobotId> robots(u.playedBy.size(), kNoId);
    robots[role] = robot;
    for (std::size_t k = 0; k < u.playedBy.size(); ++k) {
      if (k == role) continue;
      const auto& types = u.playedBy[k];
      std::optional<std::size_t> pick;
      if (count_[types.front()] > 0)
        pick = types.front();
      else
        for (std::size_t ti : types)
          if (count_[ti] > 0 && (!pick || count_[ti] > count_[*pick])) pick = ti;
      if (!pick) {
        giveBack(robots);
        return std::nullopt;
      }
      robots[k] = lowestFree(*pick);
      mark(robots[k], *pick);
    }
    return robots;
  }
  /// Frees the robots of the last successful take() again.
  void untake(const std::vector<RobotId>& robots) { giveBack(robots); }

 private:
  void mark(RobotId r, std::size_t type) {
    free_[r] = 0;
    --count_[type];
  }
  RobotId lowestFree(std::size_t type) {
    auto& list = byType_[type];
    while (!free_[list.back()]) listed_[list.back()] = 0, list.pop_back();
    return list.back();
  }
  void giveBack(const std::vector<RobotId>& robots) {
    for (RobotId r : robots) {
      if (r == kNoId) continue;
      free_[r] = 1;
      ++count_[typeOf_[r]];
      if (listed_[r]) continue;
      auto& list = byType_[typeOf_[r]];
      list.insert(std::upper_bound(list.begin(), list.end(), r, std::greater<>()), r);
      listed_[r] = 1;
    }
  }
  std::vector<std::vector<RobotId>> byType_;
  std::vector<char> free_, listed_;  // per robot: not in a template; still in its type's list
  std::vector<std::size_t> count_;   // per type: its free robots
  const std::vector<std::size_t>& typeOf_;
};

}  // namespace

SolveResult CoalitionSearchSolver::solve(const Problem& problem, const Termination& termination,
                                         const ProgressFn& progress) {
  const Team& team = problem.team;
  std::vector<CoalitionTemplate> templates;
  DefinitionCheck definitions(team);
  if (templates_) templates = *templates_;
  std::size_t read = 0, sameShape = 0, offered = templates.size();
  std::vector<Usable> usables;
  std::deque<CoalitionTemplate> parsed;  // those, at stable addresses
  // Each robot's type by its index in robotTypes(), looked up by name (every robot is a
  // type of its own in application C: a search per robot was n x n).
  const auto& types = team.robotTypes();
  std::vector<std::size_t> typeOf(team.robotCount());
  {
    std::unordered_map<std::string_view, std::size_t> typeIndex;
    for (std::size_t i = 0; i < types.size(); ++i) typeIndex.try_emplace(types[i], i);
    for (RobotId r = 0; r < team.robotCount(); ++r) {
      const auto it = typeIndex.find(team.robot(r).type);
      typeOf[r] = it == typeIndex.end() ? types.size() : it->second;
    }
  }
  std::vector<RobotId> representative(types.size(), kNoId);
  for (auto r = static_cast<RobotId>(team.robotCount()); r-- > 0;) representative[typeOf[r]] = r;
  RolePlayers players(team, representative);
  std::set<std::string> required;
  for (TypeId type : problem.task.required) required.insert(team.infoType(type).name);
  double opened = 0.0;
  std::size_t malformed = 0;  // templates that break coalitionDefect's rules, rows that cannot be read
  SkippedRows unreadable;
  if (!templates_ && store_) {  // templates are parsed when first laid
    CoalitionFilter filter;
    for (TypeId t : problem.task.required) filter.required.push_back(team.infoType(t).name);
    filter.playable = [&](std::string_view signature) { return !players(signature).empty(); };
    // Only what the packings need is read and checked: a packing lays few distinct templates
    // (2 of 273 on B-100's first), whose bodies are read, by id, and definitions checked when
    // first laid. Checking all first was most of the time where schema sets are all distinct
    // (C: 577 of 577, each set's texts hashed); a template that fails is dropped then, and only
    // the robots' urgencies of that packing counted it.
    opened = termination.elapsed();
    const auto found = store_->visitServing(filter, [&](const CoalitionCandidate& c) {
      if (auto u = usable(team, c, players)) {
        u->row = c.id;
        u->order = c.cost;
        usables.push_back(std::move(*u));
      }
    });
    offered = found.kept;
    read = found.read;
    sameShape = found.sameShape;
    unreadable = found.skipped;
  }
  const double loaded = termination.elapsed();
  for (std::size_t i = 0; i < templates.size(); ++i) {
    const CoalitionTemplate& t = templates[i];
    if (coalitionDefect(t)) {  // the packing below relies on what harvesting guarantees
      ++malformed;
      continue;
    }
    std::set<std::string> outputs;
    for (const CoalitionGoal& g : t.goals) outputs.insert(g.info);
    if (outputs != required || !everyServedRoleGetsAll(t) || !definitions.matches(t.graph)) continue;
    const std::string roles = coalitionRolesText(t), roleTypes = coalitionTypesText(t);
    if (auto u = usable(team, {0, t.cost(), t.servedCount(), roles, roleTypes}, players)) {
      u->t = &t;
      u->order = static_cast<double>(i);
      if (!resolve(team, *u)) continue;
      usables.push_back(std::move(*u));
    }
  }
  // Cheapest per robot served first, then the most robots served; ties in the store's order
  // (cost, then id) or the given one.
  std::sort(usables.begin(), usables.end(), [](const Usable& a, const Usable& b) {
    if (a.perServed != b.perServed) return a.perServed < b.perServed;
    if (a.served != b.served) return a.served > b.served;
    if (a.order != b.order) return a.order < b.order;
    return a.row < b.row;
  });
  const double prepared = termination.elapsed();

  // What each robot type can be served by: (template, served role it can play), the
  // cheapest per robot served first.
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> options(types.size());
  for (std::size_t i = 0; i < usables.size(); ++i)
    for (const ChunkRole role : usables[i].servedRoles)
      for (std::size_t ti : usables[i].playedBy[role]) options[ti].emplace_back(i, role);

  Incumbent best(problem, termination, progress);
  Rng rng(params_.seed);
  std::string from;
  std::size_t templateAssigned = 0;
  std::uint64_t packings = 0;
  double firstPacking = -1;  // when the first whole packing was laid and offered
  StopReason stopped = StopReason::Completed;
  std::vector<double> priority(usables.size()), urgency(team.robotCount());
  std::vector<RobotId> robots(team.robotCount());
  // Anytime: by default packings go on until the termination stops them.
  const std::uint64_t orderings =
      params_.orderings > 0 ? params_.orderings : (termination.remainingSeconds() ? UINT64_MAX : kUnlimitedOrderings);
  for (; packings < orderings; ++packings) {
    if (const auto reason = termination.check(packings)) {
      stopped = *reason;
      break;
    }
    // Robots with the fewest ways to be served go first, each taking the template cheapest
    // per robot served that still fits; later packings perturb both orders, seeded.
    const double noise = packings == 0 ? 0.0 : 0.5;
    for (std::size_t i = 0; i < usables.size(); ++i) priority[i] = usables[i].perServed * (1.0 + noise * rng.uniform());
    for (RobotId r = 0; r < team.robotCount(); ++r) {
      urgency[r] = static_cast<double>(options[typeOf[r]].size()) * (1.0 + noise * rng.uniform());
      robots[r] = r;
    }
    std::stable_sort(robots.begin(), robots.end(), [&](RobotId a, RobotId b) { return urgency[a] < urgency[b]; });
    TeamSolution packed;
    FreeRobots free(team, typeOf);
    std::vector<char> taken(team.robotCount(), 0);
    std::size_t served = 0;
    auto ranked = options;
    for (auto& list : ranked)
      std::stable_sort(list.begin(), list.end(),
                       [&](const auto& a, const auto& b) { return priority[a.first] < priority[b.first]; });
    for (RobotId r : robots) {
      if (taken[r]) continue;
      for (const auto& [i, role] : ranked[typeOf[r]]) {
        Usable& u = usables[i];
        if (u.dropped) continue;
        const auto bound = free.take(u, role, r, typeOf[r]);
        if (!bound) continue;
        if (!u.checked) {  // the team's limits may be tighter than the learned team's
          if (!u.t) {
            const std::size_t skippedBefore = unreadable.size();
            auto t = store_->coalitionById(u.row, &unreadable);
            // Gone (pruned by another process since it was read), unreadable, or not a
            // template harvesting makes, or its body does not match its row's roles: dropped.
            const bool bad = unreadable.size() > skippedBefore ||
                             (t && (coalitionDefect(*t) || t->robotCount() != u.playedBy.size()));
            if (!t || bad) {
              if (t && bad) ++malformed;
              free.untake(*bound);
              u.dropped = true;
              continue;
            }
            u.t = &parsed.emplace_back(std::move(*t));
            if (!definitions.matches(u.t->graph) || !resolve(team, u)) {
              free.untake(*bound);
              u.dropped = true;
              continue;
            }
          }
          TeamSolution alone;
          layOnto(alone, u, *bound);
          if (!validate(problem, alone).valid()) {
            free.untake(*bound);
            u.dropped = true;
            continue;
          }
          u.checked = true;
        }
        layOnto(packed, u, *bound);
        for (RobotId b : *bound) taken[b] = 1;
        served += u.served;
        // The first template laid is the first plan (anytime), as CA's first ordering offers
        // what it has served: the whole packing of ten thousand robots takes milliseconds.
        if (!best.has() && best.offer(packed)) from = "templates", templateAssigned = served;
        break;
      }
    }
    if (best.offer(packed)) {
      from = "templates";
      templateAssigned = served;
    }
    if (packings == 0) firstPacking = termination.elapsed();
    if (served < team.robotCount()) {
      CaParams ca;
      ca.trials = params_.caTrials;
      ca.base = packed;
      const SolveResult filled = CaSolver(ca).solve(problem, termination);
      if (best.offer(filled.solution, filled.figures, filled.stats.bestSolutionSeconds)) {
        from = "templates+schemas";
        templateAssigned = served;
      }
    }
    best.setIterations(packings + 1);
    if (usables.empty()) {
      ++packings;
      break;  // every order is the same
    }
  }
  if (packings == orderings) stopped = StopReason::IterationLimit;
  malformed += unreadable.size();
  if (malformed > 0 && hooks_.warning)
    hooks_.warning(
        fmt::format("{} coalition templates were skipped: not templates harvesting makes (a cycle, an edge "
                    "out of range, ...; written by another program?) or stored rows that cannot be read{}",
                    malformed, skippedRowsSuffix(unreadable)));
  SolveResult result = best.result(SolveStatus::Timeout, stopped);
  result.stats.extra = {{"templates_read", templates_ ? templates.size() : read},
                        {"templates_same_shape", sameShape},
                        {"templates_offered", offered},
                        {"templates_relevant", usables.size()},
                        {"templates_rejected_malformed", malformed},
                        {"packings", packings},
                        {"template_assigned", templateAssigned},
                        {"best_from", from},
                        {"open_s", opened},
                        {"load_s", loaded},
                        {"prepare_s", prepared - loaded}};
  if (firstPacking >= 0) result.stats.extra["first_packing_s"] = firstPacking;
  result.stats.extra["seed"] = params_.seed;
  result.stats.bestFrom = from;
  result.stats.preprocessSeconds = loaded;
  return result;
}

}  // namespace sbcorla
