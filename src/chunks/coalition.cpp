#include "sbcorla/chunks/coalition.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "chunk_graph.hpp"
#include "coalition_parts.hpp"
#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/model/validator.hpp"

namespace sbcorla {

std::size_t CoalitionTemplate::servedCount() const {
  std::set<ChunkRole> served;
  for (const CoalitionGoal& g : goals) served.insert(g.robot);
  return served.size();
}

std::string CoalitionTemplate::key() const {
  std::string k = "coalition|" + graph.key() + "|";
  for (const CoalitionGoal& g : goals) k += fmt::format("{}>{}:{};", g.node, static_cast<int>(g.robot), g.info);
  return k;
}

namespace {

/// Robots joined by links, relational instances and goal edges (union-find).
class RobotSets {
 public:
  explicit RobotSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::uint32_t> parent_;
};

/// Builds one coalition's template from a chosen first role: roles are numbered by first
/// appearance, processing roles in order; for each, its goals in task order, each traced
/// backwards (a node's feeders in its schema's input order), as first-level chunks are.
class CoalitionBuilder {
 public:
  CoalitionBuilder(const Problem& p, const TeamSolution& s,
                   const std::vector<std::vector<std::pair<std::uint32_t, TypeId>>>& feeders,
                   const std::vector<std::vector<std::pair<std::uint32_t, TypeId>>>& goalsOf)
      : problem_(p), team_(p.team), goalsOf_(goalsOf), tracer_(p.team, s, feeders, t_.graph, "coalition") {}

  /// `served`: the coalition's robots whose goals the template keeps (sorted), `first` one of them.
  CoalitionTemplate build(RobotId first, const std::vector<RobotId>& served) {
    t_ = CoalitionTemplate{};
    tracer_.reset();
    tracer_.roleFor(first);
    const auto& robotOf = tracer_.robotsByRole();
    for (std::size_t done = 0;; ++done) {
      if (done == robotOf.size()) {
        // Served robots not reached from the roles so far (they only take from them): the
        // one with the smallest id next, so that every one gets a role.
        const auto missing = std::find_if(served.begin(), served.end(), [&](RobotId r) { return !tracer_.hasRole(r); });
        if (missing == served.end()) break;
        tracer_.roleFor(*missing);
      }
      const RobotId robot = robotOf[done];
      if (!std::binary_search(served.begin(), served.end(), robot)) continue;  // a helper only here
      for (TypeId type : problem_.task.required)
        for (const auto& [from, info] : goalsOf_[robot])
          if (info == type)
            t_.goals.push_back({tracer_.visit(from), static_cast<ChunkRole>(done), team_.infoType(type).name});
    }
    std::sort(t_.goals.begin(), t_.goals.end(), [](const CoalitionGoal& a, const CoalitionGoal& b) {
      return std::tie(a.robot, a.info, a.node) < std::tie(b.robot, b.info, b.node);
    });
    tracer_.finish();
    return std::move(t_);
  }

 private:
  const Problem& problem_;
  const Team& team_;
  const std::vector<std::vector<std::pair<std::uint32_t, TypeId>>>& goalsOf_;
  CoalitionTemplate t_;
  ChunkGraphTracer tracer_;
};

/// Coalitions with more robots than this are built from their first member only (the
/// search for the smallest key is quadratic in the members).
constexpr std::size_t kCanonicalMembers = 64;

/// Whether a template's roles are joined by its nodes (robot and partner), edges and goals.
bool isConnected(const CoalitionTemplate& t) {
  const std::size_t roles = t.robotCount();
  if (roles <= 1) return true;
  RobotSets sets(roles);
  const auto& nodes = t.graph.nodes;
  for (const ChunkNode& n : nodes)
    if (n.about != kChunkNoRole) sets.unite(n.robot, n.about);
  for (const ChunkEdge& e : t.graph.edges) sets.unite(nodes[e.from].robot, nodes[e.to].robot);
  for (const CoalitionGoal& g : t.goals) sets.unite(nodes[g.node].robot, g.robot);
  for (std::uint32_t r = 1; r < roles; ++r)
    if (sets.find(r) != sets.find(0)) return false;
  return true;
}

}  // namespace

std::vector<CoalitionTemplate> harvestCoalitions(const Problem& problem, const TeamSolution& solution) {
  return detail::harvestCoalitions(problem, solution, detail::PartSearch::OnePerShape);
}

std::vector<CoalitionTemplate> detail::harvestCoalitions(const Problem& problem, const TeamSolution& solution,
                                                         PartSearch search) {
  const auto report = validate(problem, solution);
  if (!report.valid())
    throw std::invalid_argument("cannot harvest an invalid solution: " + report.violations.front().message);
  const Team& team = problem.team;
  detail::FeedLists feeders(solution.nodes.size()), goalsOf(team.robotCount());
  for (const SolutionEdge& e : solution.edges) {
    if (e.to.isGoal())
      goalsOf[e.to.index].push_back({e.from.index, e.info});
    else
      feeders[e.to.index].push_back({e.from.index, e.info});
  }
  // The instances that feed some goal, and the robots they join.
  std::vector<char> feedsGoal(solution.nodes.size(), 0);
  std::vector<std::uint32_t> stack;
  for (RobotId r = 0; r < team.robotCount(); ++r)
    for (const auto& [from, info] : goalsOf[r]) stack.push_back(from);
  while (!stack.empty()) {
    const std::uint32_t v = stack.back();
    stack.pop_back();
    if (feedsGoal[v]) continue;
    feedsGoal[v] = 1;
    for (const auto& [from, info] : feeders[v]) stack.push_back(from);
  }
  RobotSets sets(team.robotCount());
  std::vector<char> member(team.robotCount(), 0);
  for (std::uint32_t v = 0; v < solution.nodes.size(); ++v) {
    if (!feedsGoal[v]) continue;
    const SchemaInstance& n = solution.nodes[v];
    member[n.robot] = 1;
    if (n.about != kNoId) sets.unite(n.robot, n.about);
    for (const auto& [from, info] : feeders[v]) sets.unite(solution.nodes[from].robot, n.robot);
  }
  for (RobotId r = 0; r < team.robotCount(); ++r)
    for (const auto& [from, info] : goalsOf[r]) {
      member[r] = 1;
      sets.unite(solution.nodes[from].robot, r);
    }
  for (std::uint32_t v = 0; v < solution.nodes.size(); ++v)
    if (feedsGoal[v] && solution.nodes[v].about != kNoId) member[solution.nodes[v].about] = 1;
  std::map<std::uint32_t, std::vector<RobotId>> coalitions;
  for (RobotId r = 0; r < team.robotCount(); ++r)
    if (member[r]) coalitions[sets.find(r)].push_back(r);

  // Every coalition, and every connected part of it that keeps the goals of some of its
  // served robots (with what those goals need): a part of a valid coalition is valid on its
  // own, and parts let a new team with other numbers of each type reuse what fits.
  CoalitionBuilder builder(problem, solution, feeders, goalsOf);
  std::map<std::string, CoalitionTemplate> distinct;
  const auto keep = [&](const std::vector<RobotId>& served) {
    std::optional<CoalitionTemplate> best;
    std::string bestKey;
    try {
      for (RobotId first : served) {
        CoalitionTemplate t = builder.build(first, served);
        std::string k = t.key();
        if (!best || k < bestKey) {
          best = std::move(t);
          bestKey = std::move(k);
        }
        if (served.size() > kCanonicalMembers) break;
      }
    } catch (const std::invalid_argument&) {
      return;  // more robots than roles can number: not a reusable template
    }
    if (best && (search == detail::PartSearch::OnePerShape || isConnected(*best)))
      distinct.emplace(std::move(bestKey), std::move(*best));
  };
  for (const auto& [root, members] : coalitions) {
    std::vector<RobotId> served;
    for (RobotId r : members)
      if (!goalsOf[r].empty()) served.push_back(r);
    if (served.empty()) continue;
    if (served.size() > detail::CoalitionParts::kAllPartsUpTo) keep(served);
    const detail::CoalitionParts parts(problem, solution, feeders, goalsOf, std::move(served));
    if (search == detail::PartSearch::OnePerShape)
      parts.forEach(keep);
    else
      parts.forEachSubset(keep);
  }
  std::vector<CoalitionTemplate> out;
  for (auto& [k, t] : distinct) out.push_back(std::move(t));
  std::stable_sort(out.begin(), out.end(), [](const CoalitionTemplate& a, const CoalitionTemplate& b) {
    return a.robotCount() > b.robotCount();
  });
  return out;
}

nlohmann::ordered_json coalitionToJson(const CoalitionTemplate& c) {
  nlohmann::ordered_json j = chunkToJson(c.graph);
  j.erase("output");
  j["goals"] = nlohmann::ordered_json::array();
  for (const CoalitionGoal& g : c.goals) j["goals"].push_back({{"node", g.node}, {"robot", g.robot}, {"info", g.info}});
  return j;
}

CoalitionTemplate coalitionFromJson(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("goals") || !j.at("goals").is_array())
    throw std::invalid_argument("coalition: missing 'goals'");
  nlohmann::json graph = j;
  graph.erase("goals");
  graph["output"] = "";
  CoalitionTemplate c;
  c.graph = chunkFromJson(graph);
  for (const auto& g : j.at("goals")) {
    if (!g.is_object() || !g.contains("node") || !g.contains("robot") || !g.contains("info") ||
        !g.at("node").is_number_unsigned() || !g.at("robot").is_number_unsigned() || !g.at("info").is_string())
      throw std::invalid_argument("coalition goal: needs node, robot (numbers) and info (a type name): " + g.dump());
    const auto node = g.at("node").get<unsigned>(), robot = g.at("robot").get<unsigned>();
    if (node >= c.graph.nodes.size()) throw std::invalid_argument("coalition goal: 'node' out of range");
    if (robot >= c.graph.robotCount()) throw std::invalid_argument("coalition goal: 'robot' out of range");
    c.goals.push_back(
        {static_cast<std::uint16_t>(node), static_cast<ChunkRole>(robot), g.at("info").get<std::string>()});
  }
  return c;
}

// Sections split by '|', items by ' ', fields by ':' (names never hold those characters):
//   types|schema:role:robot:about ...|from:to:info ...|node:robot:info ...|cost|fingerprint
std::string coalitionToText(const CoalitionTemplate& c) {
  std::string t;
  for (const auto& type : c.graph.robotTypes) t += (t.empty() ? "" : " ") + type;
  t += '|';
  for (std::size_t i = 0; i < c.graph.nodes.size(); ++i) {
    const ChunkNode& n = c.graph.nodes[i];
    const char role = n.role == Role::Send ? 's' : n.role == Role::Receive ? 'r' : '-';
    t += fmt::format("{}{}:{}:{}:{}", i ? " " : "", n.schema, role, static_cast<int>(n.robot),
                     n.about == kChunkNoRole ? std::string("-") : std::to_string(n.about));
  }
  t += '|';
  for (std::size_t i = 0; i < c.graph.edges.size(); ++i)
    t += fmt::format("{}{}:{}:{}", i ? " " : "", c.graph.edges[i].from, c.graph.edges[i].to, c.graph.edges[i].info);
  t += '|';
  for (std::size_t i = 0; i < c.goals.size(); ++i)
    t += fmt::format("{}{}:{}:{}", i ? " " : "", c.goals[i].node, static_cast<int>(c.goals[i].robot), c.goals[i].info);
  return t + fmt::format("|{:.17g}|{}", c.graph.cost, c.graph.fingerprint);
}

namespace {

/// Calls `each` with every piece of `text` between `by`s (none for an empty text). No
/// vectors: a search parses hundreds of templates of ~40 nodes and edges before its first
/// packing, and the allocations were most of the time.
template <class Each>
void forEachPiece(std::string_view text, char by, Each&& each) {
  if (text.empty()) return;
  for (std::size_t at = 0;;) {
    const std::size_t next = text.find(by, at);
    each(text.substr(at, next == std::string_view::npos ? std::string_view::npos : next - at));
    if (next == std::string_view::npos) return;
    at = next + 1;
  }
}

std::size_t pieceCount(std::string_view text, char by) {
  return text.empty() ? 0 : static_cast<std::size_t>(std::count(text.begin(), text.end(), by)) + 1;
}

/// Splits `text` at `by` into `f`; returns the number of pieces (more than N when there are).
template <std::size_t N>
std::size_t splitInto(std::string_view text, char by, std::array<std::string_view, N>& f) {
  std::size_t n = 0;
  forEachPiece(text, by, [&](std::string_view piece) {
    if (n < N) f[n] = piece;
    ++n;
  });
  return n;
}

unsigned number(std::string_view w, unsigned limit) {
  unsigned v = 0;
  const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  if (ec != std::errc() || p != w.data() + w.size() || v >= limit)
    throw std::invalid_argument("coalition text: bad number '" + std::string(w) + "'");
  return v;
}

}  // namespace

CoalitionTemplate coalitionFromText(std::string_view text) {
  std::array<std::string_view, 6> sections;
  if (splitInto(text, '|', sections) != 6) throw std::invalid_argument("coalition text: expected 6 sections");
  CoalitionTemplate c;
  c.graph.robotTypes.reserve(pieceCount(sections[0], ' '));
  forEachPiece(sections[0], ' ', [&](std::string_view type) { c.graph.robotTypes.emplace_back(type); });
  const auto roles = static_cast<unsigned>(c.graph.robotTypes.size());
  if (roles == 0) throw std::invalid_argument("coalition text: no roles");
  c.graph.nodes.reserve(pieceCount(sections[1], ' '));
  forEachPiece(sections[1], ' ', [&](std::string_view item) {
    std::array<std::string_view, 4> f;
    if (splitInto(item, ':', f) != 4 || f[1].size() != 1)
      throw std::invalid_argument("coalition text: bad node '" + std::string(item) + "'");
    ChunkNode& n = c.graph.nodes.emplace_back();
    n.schema = std::string(f[0]);
    n.role = f[1][0] == 's' ? Role::Send : f[1][0] == 'r' ? Role::Receive : Role::None;
    n.robot = static_cast<ChunkRole>(number(f[2], roles));
    if (f[3] != "-") n.about = static_cast<ChunkRole>(number(f[3], roles));
  });
  const auto nodes = static_cast<unsigned>(c.graph.nodes.size());
  c.graph.edges.reserve(pieceCount(sections[2], ' '));
  forEachPiece(sections[2], ' ', [&](std::string_view item) {
    std::array<std::string_view, 3> f;
    if (splitInto(item, ':', f) != 3)
      throw std::invalid_argument("coalition text: bad edge '" + std::string(item) + "'");
    c.graph.edges.push_back({static_cast<std::uint16_t>(number(f[0], nodes)),
                             static_cast<std::uint16_t>(number(f[1], nodes)), std::string(f[2])});
  });
  c.goals.reserve(pieceCount(sections[3], ' '));
  forEachPiece(sections[3], ' ', [&](std::string_view item) {
    std::array<std::string_view, 3> f;
    if (splitInto(item, ':', f) != 3)
      throw std::invalid_argument("coalition text: bad goal '" + std::string(item) + "'");
    c.goals.push_back({static_cast<std::uint16_t>(number(f[0], nodes)), static_cast<ChunkRole>(number(f[1], roles)),
                       std::string(f[2])});
  });
  double cost = 0;
  const auto [p, ec] = std::from_chars(sections[4].data(), sections[4].data() + sections[4].size(), cost);
  if (ec != std::errc() || p != sections[4].data() + sections[4].size())
    throw std::invalid_argument("coalition text: bad cost '" + std::string(sections[4]) + "'");
  c.graph.cost = cost;
  c.graph.fingerprint = std::string(sections[5]);
  return c;
}

}  // namespace sbcorla
