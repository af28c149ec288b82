#include "coalition_parts.hpp"

#include <algorithm>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include <fmt/format.h>

namespace sbcorla::detail {

namespace {

/// Every robot that the instances feeding robot `r`'s goals are on or about, with `r`, ascending.
std::vector<RobotId> robotsInvolved(const TeamSolution& s, const FeedLists& feeders, const FeedLists& goalsOf,
                                    RobotId r) {
  std::vector<RobotId> robots{r};
  std::unordered_set<std::uint32_t> seen;
  std::vector<std::uint32_t> stack;
  for (const auto& [from, info] : goalsOf[r]) stack.push_back(from);
  while (!stack.empty()) {
    const std::uint32_t v = stack.back();
    stack.pop_back();
    if (!seen.insert(v).second) continue;
    robots.push_back(s.nodes[v].robot);
    if (s.nodes[v].about != kNoId) robots.push_back(s.nodes[v].about);
    for (const auto& [from, info] : feeders[v]) stack.push_back(from);
  }
  std::sort(robots.begin(), robots.end());
  robots.erase(std::unique(robots.begin(), robots.end()), robots.end());
  return robots;
}

/// A text that is equal for two robots exactly when one's plan is the other's with the two
/// exchanged: the traversal the template builder makes from the robot's goals, with its own
/// instances (on it or about it) written by their fields and every other instance by its
/// node index. Only asked of robots whose own instances feed nobody else, so the traversal
/// can stop at another's instance: what feeds it is the same for both.
std::string twinDescription(const Problem& p, const TeamSolution& s, const FeedLists& feeders, const FeedLists& goalsOf,
                            RobotId r) {
  const Team& team = p.team;
  std::string out = fmt::format("{}|", team.robot(r).type);
  std::unordered_map<std::uint32_t, std::size_t> seen;
  const auto tag = [&](RobotId x) {
    return x == r ? std::string("s") : x == kNoId ? std::string("-") : std::to_string(x);
  };
  const auto visit = [&](const auto& self, std::uint32_t v) -> void {
    if (auto it = seen.find(v); it != seen.end()) {
      out += fmt::format("#{};", it->second);
      return;
    }
    seen.emplace(v, seen.size());
    const SchemaInstance& n = s.nodes[v];
    if (n.robot != r && n.about != r) {
      out += fmt::format("G{};", v);
      return;
    }
    out += fmt::format("L{}/{}/{}/{}(", n.schema, static_cast<int>(n.role), tag(n.robot), tag(n.about));
    const auto& feeds = feeders[v];
    if (n.role == Role::Receive) {
      out += fmt::format("{}:", feeds.front().second);
      self(self, feeds.front().first);
    } else {
      for (TypeId in : team.inputsOf(n.schema, n.role)) {
        const auto f = std::find_if(feeds.begin(), feeds.end(), [&](const auto& e) { return e.second == in; });
        self(self, f->first);
      }
    }
    out += ')';
  };
  for (TypeId type : p.task.required)
    for (const auto& [from, info] : goalsOf[r])
      if (info == type) {
        out += fmt::format("g{}:", type);
        visit(visit, from);
      }
  return out;
}

bool intersect(const std::vector<RobotId>& a, const std::vector<RobotId>& b) {
  for (auto i = a.begin(), j = b.begin(); i != a.end() && j != b.end();) {
    if (*i == *j) return true;
    if (*i < *j)
      ++i;
    else
      ++j;
  }
  return false;
}

}  // namespace

CoalitionParts::CoalitionParts(const Problem& problem, const TeamSolution& solution, const FeedLists& feeders,
                               const FeedLists& goalsOf, std::vector<RobotId> served)
    : served_(std::move(served)) {
  const std::size_t n = served_.size();
  for (RobotId r : served_) robotsOf_.push_back(robotsInvolved(solution, feeders, goalsOf, r));
  if (n <= kAllPartsUpTo) return;  // every subset is tried: no classes needed

  // A robot is a twin candidate when no other served robot's part involves it.
  std::vector<char> leaf(n, 1);
  for (std::size_t i = 0; i < n; ++i)
    for (RobotId q : robotsOf_[i])
      if (q != served_[i])
        if (auto it = std::lower_bound(served_.begin(), served_.end(), q); it != served_.end() && *it == q)
          leaf[static_cast<std::size_t>(it - served_.begin())] = 0;
  std::unordered_map<std::string, std::uint32_t> classOfText;
  std::vector<std::uint32_t> classOf(n);  // per served robot
  for (std::size_t i = 0; i < n; ++i) {
    auto c = static_cast<std::uint32_t>(members_.size());
    if (leaf[i]) {
      const auto [it, added] = classOfText.emplace(twinDescription(problem, solution, feeders, goalsOf, served_[i]), c);
      c = it->second;
    }
    if (c == members_.size()) members_.emplace_back();
    members_[c].push_back(served_[i]);
    classOf[i] = c;
  }

  // Classes overlap when parts of their members involve a common robot; by the twin
  // property this holds for every pair of members or none.
  std::unordered_map<RobotId, std::vector<std::uint32_t>> classesInvolving;
  for (std::size_t i = 0; i < n; ++i)
    for (RobotId q : robotsOf_[i]) classesInvolving[q].push_back(classOf[i]);
  near_.resize(members_.size());
  selfNear_.assign(members_.size(), 0);
  for (auto& [robot, classes] : classesInvolving) {
    std::sort(classes.begin(), classes.end());
    for (std::size_t k = 1; k < classes.size(); ++k)
      if (classes[k] == classes[k - 1]) selfNear_[classes[k]] = 1;
    classes.erase(std::unique(classes.begin(), classes.end()), classes.end());
    for (std::uint32_t a : classes)
      for (std::uint32_t b : classes)
        if (a != b) near_[a].push_back(b);
  }
  for (auto& list : near_) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
}

bool CoalitionParts::adjacent(std::size_t a, std::size_t b) const { return intersect(robotsOf_[a], robotsOf_[b]); }

bool CoalitionParts::connected(const std::vector<std::size_t>& picked) const {
  std::vector<char> reached(picked.size(), 0);
  std::vector<std::size_t> stack{0};
  reached[0] = 1;
  std::size_t count = 1;
  while (!stack.empty()) {
    const std::size_t k = stack.back();
    stack.pop_back();
    for (std::size_t m = 0; m < picked.size(); ++m)
      if (!reached[m] && adjacent(picked[k], picked[m])) {
        reached[m] = 1;
        ++count;
        stack.push_back(m);
      }
  }
  return count == picked.size();
}

void CoalitionParts::subsets(std::size_t largest,
                             const std::function<void(const std::vector<std::size_t>&)>& visit) const {
  std::vector<std::size_t> pick;  // indexes into served_, ascending
  const auto walk = [&](const auto& self, std::size_t next) -> void {
    if (!pick.empty()) visit(pick);
    if (pick.size() == largest) return;
    for (std::size_t i = next; i < served_.size(); ++i) {
      pick.push_back(i);
      self(self, i + 1);
      pick.pop_back();
    }
  };
  walk(walk, 0);
}

void CoalitionParts::forEachSubset(const std::function<void(const std::vector<RobotId>&)>& visit) const {
  const std::size_t largest = served_.size() <= kAllPartsUpTo ? served_.size() : kPartSize;
  std::vector<RobotId> part;
  subsets(largest, [&](const std::vector<std::size_t>& picked) {
    part.clear();
    for (std::size_t i : picked) part.push_back(served_[i]);
    visit(part);
  });
}

void CoalitionParts::visitOrders(std::vector<std::uint32_t> classes,
                                 const std::function<void(const std::vector<RobotId>&)>& visit) const {
  std::sort(classes.begin(), classes.end());
  std::vector<RobotId> part;
  do {
    // The subset with the smallest ids whose classes, by id, come in this order, if any.
    part.clear();
    for (std::uint32_t c : classes) {
      const auto& m = members_[c];
      const auto it = part.empty() ? m.begin() : std::upper_bound(m.begin(), m.end(), part.back());
      if (it == m.end()) break;
      part.push_back(*it);
    }
    if (part.size() == classes.size()) visit(part);
  } while (std::next_permutation(classes.begin(), classes.end()));
}

void CoalitionParts::forEach(const std::function<void(const std::vector<RobotId>&)>& visit) const {
  if (served_.size() <= kAllPartsUpTo) {
    std::vector<RobotId> part;
    subsets(served_.size(), [&](const std::vector<std::size_t>& picked) {
      if (!connected(picked)) return;
      part.clear();
      for (std::size_t i : picked) part.push_back(served_[i]);
      visit(part);
    });
    return;
  }
  static_assert(kPartSize == 3, "the connected class multisets below are those of up to three robots");
  const auto count = static_cast<std::uint32_t>(members_.size());
  const auto touch = [&](std::uint32_t a, std::uint32_t b) {
    return std::binary_search(near_[a].begin(), near_[a].end(), b);
  };
  for (std::uint32_t c = 0; c < count; ++c) {
    const std::size_t size = members_[c].size();
    visitOrders({c}, visit);
    if (size >= 2 && selfNear_[c]) visitOrders({c, c}, visit);
    if (size >= 3 && selfNear_[c]) visitOrders({c, c, c}, visit);
    const auto& nc = near_[c];
    for (std::size_t i = 0; i < nc.size(); ++i) {
      if (nc[i] > c) visitOrders({c, nc[i]}, visit);
      if (size >= 2) visitOrders({c, c, nc[i]}, visit);  // both of c touch it
      // Three classes are connected when one of them (here c) touches the other two; a
      // triangle is visited from its smallest class only.
      for (std::size_t j = i + 1; j < nc.size(); ++j)
        if (!touch(nc[i], nc[j]) || (c < nc[i] && c < nc[j])) visitOrders({c, nc[i], nc[j]}, visit);
    }
  }
}

}  // namespace sbcorla::detail
