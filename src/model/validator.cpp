#include "sbcorla/model/validator.hpp"

#include <algorithm>
#include <span>
#include <tuple>

#include <fmt/format.h>

#include "adjacency.hpp"

namespace sbcorla {

std::string_view ruleName(Rule rule) {
  switch (rule) {
    case Rule::Reference: return "reference";
    case Rule::Instance: return "instance";
    case Rule::About: return "about";
    case Rule::Sensor: return "sensor";
    case Rule::Edge: return "edge";
    case Rule::Link: return "link";
    case Rule::Subject: return "subject";
    case Rule::Goal: return "goal";
    case Rule::Feed: return "feed";
    case Rule::Cycle: return "cycle";
    case Rule::Idle: return "idle";
    case Rule::Mth: return "mth";
    case Rule::Mss: return "mss";
    case Rule::Figures: return "figures";
  }
  return "?";
}

bool ValidationReport::has(Rule rule) const {
  return std::any_of(violations.begin(), violations.end(), [&](const Violation& v) { return v.rule == rule; });
}

namespace {

class Validator {
 public:
  Validator(const Problem& problem, const TeamSolution& solution)
      : problem_(problem), team_(problem.team), task_(problem.task), sol_(solution) {}

  ValidationReport run() {
    checkNodes();
    checkEdges();
    checkFeeds();
    checkGoalMultiplicity();
    checkAcyclic();
    checkIdle();
    checkMaxHelp();
    checkMaxSubteam();
    if (!report_.has(Rule::Reference)) report_.figures = computeFigures(problem_, sol_);
    return std::move(report_);
  }

 private:
  template <class... Args>
  void fail(Rule rule, fmt::format_string<Args...> f, Args&&... args) {
    report_.violations.push_back({rule, fmt::format(f, std::forward<Args>(args)...)});
  }

  std::string node(std::uint32_t i) const { return sol_.name(team_, NodeRef::instance(i)); }
  std::string ref(NodeRef r) const { return sol_.name(team_, r); }
  /// An edge's name, made only for a message: valid graphs never pay for it.
  std::string label(const SolutionEdge& e) const { return ref(e.from) + "->" + ref(e.to); }
  std::string robot(RobotId r) const { return r < team_.robotCount() ? team_.robot(r).id : "none"; }
  std::string type(TypeId t) const { return t < team_.infoTypes().size() ? team_.infoType(t).name : "none"; }
  const SchemaInstance& at(std::uint32_t i) const { return sol_.nodes[i]; }

  bool endOk(NodeRef r) const {
    return r.isGoal() ? r.index < team_.robotCount() : (r.index < sol_.nodes.size() && usable_[r.index]);
  }

  /// Robot the output of node i is about (kNoId when it has no output).
  RobotId outputSubject(std::uint32_t i) const {
    const TypeId t = team_.outputOf(at(i).schema, at(i).role);
    if (t == kNoId) return kNoId;
    return team_.isOther(t) ? at(i).about : at(i).robot;
  }

  void checkNodes() {
    const auto n = sol_.nodes.size();
    usable_.assign(n, false);
    // Each node's first equal node (same robot, schema, role and about), or itself.
    std::vector<std::tuple<RobotId, SchemaId, Role, RobotId, std::uint32_t>> keys(n);
    for (std::uint32_t i = 0; i < n; ++i) keys[i] = {at(i).robot, at(i).schema, at(i).role, at(i).about, i};
    std::sort(keys.begin(), keys.end());  // equal instances end up adjacent, lowest index first
    std::vector<std::uint32_t> firstEqual(n);
    for (std::size_t k = 0; k < n; ++k) {
      const auto same = [&](std::size_t a, std::size_t b) {
        return std::get<0>(keys[a]) == std::get<0>(keys[b]) && std::get<1>(keys[a]) == std::get<1>(keys[b]) &&
               std::get<2>(keys[a]) == std::get<2>(keys[b]) && std::get<3>(keys[a]) == std::get<3>(keys[b]);
      };
      const std::uint32_t i = std::get<4>(keys[k]);
      firstEqual[i] = k > 0 && same(k - 1, k) ? firstEqual[std::get<4>(keys[k - 1])] : i;
    }
    for (std::uint32_t i = 0; i < n; ++i) {
      const SchemaInstance& v = at(i);
      if (v.robot >= team_.robotCount() || v.schema >= team_.schemas().size()) {
        fail(Rule::Reference, "node {}: unknown robot or schema", node(i));
        continue;
      }
      const Schema& s = team_.schema(v.schema);
      bool roleOk = true;
      if (s.isCommunication() && v.role == Role::None) {
        fail(Rule::Instance, "node {}: communication schema {} needs role send or receive", node(i), s.name);
        roleOk = false;
      } else if (!s.isCommunication() && v.role != Role::None) {
        fail(Rule::Instance, "node {}: role {} on non-communication schema {}", node(i), roleName(v.role), s.name);
        roleOk = false;
      }
      if (!team_.hasSchema(v.robot, v.schema)) {
        std::string need;
        for (SensorId sensor : s.sensors) need += (need.empty() ? "" : ", ") + team_.sensor(sensor).name;
        fail(Rule::Sensor, "node {}: robot {} lacks sensors for {} (needs {})", node(i), robot(v.robot), s.name, need);
      }
      if (roleOk) {
        const bool relational = team_.isRelational(v.schema, v.role);
        if (relational && (v.about == kNoId || v.about >= team_.robotCount() || v.about == v.robot)) {
          fail(Rule::About, "node {}: relational instance needs about = another robot of the team, got {}", node(i),
               robot(v.about));
        } else if (!relational && v.about != kNoId) {
          fail(Rule::About, "node {}: about on a non-relational instance", node(i));
        } else {
          usable_[i] = true;
        }
      }
      if (firstEqual[i] != i)
        fail(Rule::Instance, "node {}: duplicate of node {} (same robot, schema, role and about)",
             sol_.describe(team_, i), node(firstEqual[i]));
    }
  }

  void checkEdges() {
    inputs_.clear();
    for (const SolutionEdge& e : sol_.edges) {
      if (e.from.isGoal()) {
        fail(Rule::Edge, "edge {}: goal nodes have no outputs", label(e));
        continue;
      }
      if (e.info >= team_.infoTypes().size()) {
        fail(Rule::Reference, "edge {}: unknown information type", label(e));
        continue;
      }
      if ((!e.to.isGoal() && e.to.index >= sol_.nodes.size()) || (e.to.isGoal() && e.to.index >= team_.robotCount()) ||
          e.from.index >= sol_.nodes.size()) {
        fail(Rule::Reference, "edge {}: unknown node", label(e));
        continue;
      }
      // Counts first, so that a broken node does not also make its neighbours look unfed.
      const std::uint32_t a = e.from.index;
      if (e.to.isGoal()) {
        goalEdges_.emplace_back(e.to.index, e.info);
      } else {
        inputs_.emplace_back(e.to.index, e.info);
        const SchemaInstance& va = at(a);
        const SchemaInstance& vb = at(e.to.index);
        if (va.role == Role::Send && vb.role == Role::Receive && va.robot != vb.robot)
          links_.emplace_back(va.robot, vb.robot);
      }
      if (!endOk(e.from) || !endOk(e.to)) continue;  // the node's own problem is reported already
      if (e.to.isGoal())
        checkGoalEdge(e, a, e.to.index, e.info);
      else
        checkNodeEdge(e, a, e.to.index, e.info);
    }
    std::sort(inputs_.begin(), inputs_.end());
  }

  void checkGoalEdge(const SolutionEdge& e, std::uint32_t a, RobotId r, TypeId info) {
    const SchemaInstance& v = at(a);
    if (v.robot != r) fail(Rule::Goal, "goal edge {} crosses robots", label(e));
    if (v.role == Role::Send) {
      fail(Rule::Goal, "goal edge {}: a send node feeds only links", label(e));
      return;
    }
    const TypeId out = team_.outputOf(v.schema, v.role);
    if (info != out)
      fail(Rule::Edge, "goal edge {} carries {}, but {} outputs {}", label(e), type(info), node(a), type(out));
    if (std::find(task_.required.begin(), task_.required.end(), info) == task_.required.end()) {
      fail(Rule::Goal, "goal edge {} carries {}, which the task does not require", label(e), type(info));
      return;
    }
    if (info != out || v.robot != r) return;
    const RobotId subject = outputSubject(a);
    if (team_.isOther(info) ? subject == r : subject != r)
      fail(Rule::Subject, "goal edge {}: {} is about {}, goal:{} needs it about {}", label(e), type(info),
           robot(subject), robot(r), team_.isOther(info) ? "another robot" : robot(r));
  }

  void checkNodeEdge(const SolutionEdge& e, std::uint32_t a, std::uint32_t b, TypeId info) {
    const SchemaInstance& va = at(a);
    const SchemaInstance& vb = at(b);
    if (va.role == Role::Send || vb.role == Role::Receive) {
      if (!(va.role == Role::Send && vb.role == Role::Receive && va.schema == vb.schema && va.robot != vb.robot)) {
        if (va.role == Role::Send)
          fail(Rule::Link, "edge {}: a send node may only link to the receive node of the same schema on another robot",
               label(e));
        else
          fail(Rule::Link,
               "edge {}: a receive node is fed only by a link from a send node of its schema on another robot",
               label(e));
        return;
      }
      const Schema& c = team_.schema(va.schema);
      if (info != c.send) {
        fail(Rule::Edge, "link {} carries {}, but {} sends {}", label(e), type(info), c.name, type(c.send));
        return;
      }
      const RobotId q = team_.isOther(c.send) ? va.about : va.robot;
      if (!team_.isOther(c.receive)) {
        if (q != vb.robot)
          fail(Rule::Subject, "link {}: transmits information about {}, received as {}'s own {}", label(e), robot(q),
               robot(vb.robot), type(c.receive));
      } else if (vb.about != q || q == vb.robot) {
        fail(Rule::Subject, "link {}: transmits information about {}, received as {} about {}", label(e), robot(q),
             type(c.receive), robot(vb.about));
      }
      return;
    }
    if (va.robot != vb.robot) {
      fail(Rule::Edge, "edge {}: only links may cross robots", label(e));
      return;
    }
    const TypeId out = team_.outputOf(va.schema, va.role);
    if (info != out) {
      fail(Rule::Edge, "edge {} carries {}, but {} outputs {}", label(e), type(info), node(a), type(out));
      return;
    }
    const auto inputs = team_.inputsOf(vb.schema, vb.role);
    if (std::find(inputs.begin(), inputs.end(), info) == inputs.end()) {
      fail(Rule::Edge, "edge {}: {} has no input {}", label(e), node(b), type(info));
      return;
    }
    const RobotId subject = outputSubject(a);
    const RobotId wanted = team_.isOther(info) ? vb.about : vb.robot;
    if (subject != wanted)
      fail(Rule::Subject, "edge {}: {} is about {}, {} needs it about {}", label(e), type(info), robot(subject),
           node(b), robot(wanted));
  }

  void checkFeeds() {
    auto next = inputs_.begin();  // inputs_ is sorted by node, then type
    for (std::uint32_t b = 0; b < sol_.nodes.size(); ++b) {
      const auto first = next;
      while (next != inputs_.end() && next->first == b) ++next;
      if (!usable_[b]) continue;
      const SchemaInstance& v = at(b);
      const auto fed = static_cast<std::size_t>(next - first);
      if (v.role == Role::Receive) {
        if (fed != 1) fail(Rule::Feed, "node {}: receive node fed by {} links", sol_.describe(team_, b), fed);
        continue;
      }
      for (TypeId t : team_.inputsOf(v.schema, v.role)) {
        const auto k = std::count_if(first, next, [t](const auto& in) { return in.second == t; });
        if (k != 1) fail(Rule::Feed, "node {}: input {} fed {} times", sol_.describe(team_, b), type(t), k);
      }
    }
  }

  void checkGoalMultiplicity() {
    std::sort(goalEdges_.begin(), goalEdges_.end());
    for (std::size_t i = 0; i < goalEdges_.size();) {
      std::size_t j = i;
      while (j < goalEdges_.size() && goalEdges_[j] == goalEdges_[i]) ++j;
      if (j - i > 1)
        fail(Rule::Goal, "goal:{} has {} edges for {}", robot(goalEdges_[i].first), j - i, type(goalEdges_[i].second));
      i = j;
    }
  }

  /// Edges between in-range instances, as adjacency lists (both directions).
  void buildAdjacency() {
    const auto n = static_cast<std::uint32_t>(sol_.nodes.size());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> arcs, goalArcs;
    for (const SolutionEdge& e : sol_.edges) {
      if (e.from.isGoal() || e.from.index >= n) continue;
      if (e.to.isGoal()) {
        if (e.to.index < team_.robotCount()) goalArcs.emplace_back(e.to.index, e.from.index);
      } else if (e.to.index < n) {
        arcs.emplace_back(e.from.index, e.to.index);
      }
    }
    out_.build(n, arcs, false);
    in_.build(n, arcs, true);
    goalIn_.build(static_cast<std::uint32_t>(team_.robotCount()), goalArcs, false);
  }

  void checkAcyclic() {
    buildAdjacency();
    const auto n = sol_.nodes.size();
    std::vector<std::size_t> indegree(n);
    for (std::uint32_t v = 0; v < n; ++v) indegree[v] = in_[v].size();
    std::vector<std::uint32_t> ready;
    for (std::uint32_t v = 0; v < n; ++v)
      if (indegree[v] == 0) ready.push_back(v);
    std::size_t done = 0;
    while (!ready.empty()) {
      const auto v = ready.back();
      ready.pop_back();
      ++done;
      for (auto w : out_[v])
        if (--indegree[w] == 0) ready.push_back(w);
    }
    if (done == n) return;
    std::string members;
    int shown = 0;
    for (std::uint32_t v = 0; v < n && shown < 8; ++v)
      if (indegree[v] > 0) {
        members += (shown++ ? ", " : "") + node(v);
      }
    fail(Rule::Cycle, "graph has a cycle (among {})", members);
  }

  void checkIdle() {
    const auto n = sol_.nodes.size();
    std::vector<bool> reaches(n, false);
    std::vector<std::uint32_t> stack;
    for (RobotId r = 0; r < team_.robotCount(); ++r)
      for (auto v : goalIn_[r])
        if (!reaches[v]) reaches[v] = true, stack.push_back(v);
    while (!stack.empty()) {
      const auto v = stack.back();
      stack.pop_back();
      for (auto u : in_[v])
        if (!reaches[u]) reaches[u] = true, stack.push_back(u);
    }
    for (std::uint32_t v = 0; v < n; ++v)
      if (!reaches[v]) fail(Rule::Idle, "node {} reaches no goal", sol_.describe(team_, v));
  }

  void checkMaxHelp() {
    std::sort(links_.begin(), links_.end());
    links_.erase(std::unique(links_.begin(), links_.end()), links_.end());
    for (std::size_t i = 0; i < links_.size();) {
      std::size_t j = i;
      std::string to;
      for (; j < links_.size() && links_[j].first == links_[i].first; ++j)
        to += (j > i ? ", " : "") + robot(links_[j].second);
      if (static_cast<long>(j - i) > team_.limits().maxHelp)
        fail(Rule::Mth, "robot {} links to {} robots ({}) > max_help {}", robot(links_[i].first), j - i, to,
             team_.limits().maxHelp);
      i = j;
    }
  }

  void checkMaxSubteam() {
    const auto n = sol_.nodes.size();
    std::vector<std::uint32_t> stamp(n, kNoId);
    std::vector<std::uint32_t> robotStamp(team_.robotCount(), kNoId);
    std::vector<std::uint32_t> stack;
    std::vector<RobotId> robots;
    for (RobotId r = 0; r < team_.robotCount(); ++r) {
      if (goalIn_[r].empty()) continue;
      robots.assign(1, r);
      robotStamp[r] = r;
      for (auto v : goalIn_[r])
        if (stamp[v] != r) stamp[v] = r, stack.push_back(v);
      while (!stack.empty()) {
        const auto v = stack.back();
        stack.pop_back();
        const RobotId owner = at(v).robot;
        if (owner < team_.robotCount() && robotStamp[owner] != r) robotStamp[owner] = r, robots.push_back(owner);
        for (auto u : in_[v])
          if (stamp[u] != r) stamp[u] = r, stack.push_back(u);
      }
      if (static_cast<long>(robots.size()) > team_.limits().maxSubteam) {
        std::sort(robots.begin(), robots.end());
        std::string names;
        for (RobotId x : robots) names += (names.empty() ? "" : ", ") + robot(x);
        fail(Rule::Mss, "goal:{} draws on {} robots ({}) > max_subteam {}", robot(r), robots.size(), names,
             team_.limits().maxSubteam);
      }
    }
  }

  const Problem& problem_;
  const Team& team_;
  const Task& task_;
  const TeamSolution& sol_;
  ValidationReport report_;
  std::vector<bool> usable_;
  std::vector<std::pair<std::uint32_t, TypeId>> inputs_;  ///< (node, type) of every edge into a node
  std::vector<std::pair<RobotId, TypeId>> goalEdges_;
  std::vector<std::pair<RobotId, RobotId>> links_;
  detail::Adjacency out_, in_, goalIn_;
};

}  // namespace

ValidationReport validate(const Problem& problem, const TeamSolution& solution) {
  return Validator(problem, solution).run();
}

}  // namespace sbcorla
