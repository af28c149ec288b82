#include "support/brute_force.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "sbcorla/model/validator.hpp"

namespace sbcorla::test {

namespace {

using Mask = std::uint64_t;
Mask bit(RobotId r) { return Mask{1} << r; }

/// "Any robot but the consumer's": the subject of a goal demand for a required `other` type.
constexpr RobotId kAnyOther = kNoId - 1;

class Search {
 public:
  Search(const Problem& problem, std::uint64_t budget, BruteForceResult& result)
      : p_(problem),
        team_(problem.team),
        n_(static_cast<RobotId>(problem.team.robotCount())),
        budget_(budget),
        res_(result) {
    if (team_.robotCount() > 63) throw std::invalid_argument("bruteForceOptimum: tiny teams only");
    sensorCount_.assign(n_, std::vector<int>(team_.sensors().size(), 0));
    linkCount_.assign(n_, std::vector<int>(n_, 0));
    targets_.assign(n_, 0);
    goalIn_.assign(n_, {});
    computeProducible();
  }

  [[nodiscard]] bool stopped() const { return stopped_; }

  /// Every valid solution whose goal edges serve exactly the robots of `targets` fully.
  void run(Mask targets) {
    want_ = static_cast<std::size_t>(std::popcount(targets));
    for (RobotId r = 0; r < n_; ++r) {
      if (!(targets & bit(r))) continue;
      for (TypeId t : p_.task.required) open_.push_back({NodeRef::goal(r), t, team_.isOther(t) ? kAnyOther : r, r});
    }
    dfs();
    open_.clear();
  }

 private:
  /// An input (or goal type) still to be fed: `consumer` on `robot` needs `type` about `subject`.
  struct Demand {
    NodeRef consumer;
    TypeId type;
    RobotId subject;
    RobotId robot;
  };
  enum class Kind : unsigned char { Reuse, Plain, Receive };
  /// One way to feed a demand.
  struct Option {
    Kind kind;
    std::uint32_t node = kNoId;   ///< Reuse: the node; Receive: an existing send node or kNoId
    SchemaId schema = kNoId;      ///< Plain / Receive
    RobotId about = kNoId;        ///< Plain: partner; Receive: the receive node's about
    RobotId sender = kNoId;       ///< Receive
    RobotId transmitted = kNoId;  ///< Receive: subject of what the link carries
    double estimate = 0.0;        ///< cost it adds at once (for trying cheap options first)
  };
  using Key = std::tuple<RobotId, SchemaId, Role, RobotId>;
  struct Mark {
    std::size_t nodes, edges, open;
    double cost;
  };

  // ---- static reachability: can robot r hold `t` about q at all (ignoring limits)?
  std::size_t idx(RobotId r, TypeId t, RobotId q) const { return (static_cast<std::size_t>(r) * types_ + t) * n_ + q; }
  bool producible(RobotId r, TypeId t, RobotId q) const { return prod_[idx(r, t, q)] != 0; }

  bool inputsProducible(RobotId r, SchemaId s, RobotId partner) const {
    for (TypeId in : team_.schema(s).inputs) {
      const RobotId subject = team_.isOther(in) ? partner : r;
      if (subject == kNoId || !producible(r, in, subject)) return false;
    }
    return true;
  }

  void computeProducible() {
    types_ = team_.infoTypes().size();
    prod_.assign(static_cast<std::size_t>(n_) * types_ * n_, 0);
    bool changed = true;
    auto set = [&](RobotId r, TypeId t, RobotId q) {
      if (!prod_[idx(r, t, q)]) prod_[idx(r, t, q)] = 1, changed = true;
    };
    while (changed) {
      changed = false;
      for (RobotId r = 0; r < n_; ++r) {
        for (SchemaId s : team_.schemasOf(r)) {
          const Schema& sc = team_.schema(s);
          if (!sc.isCommunication()) {
            const TypeId t = sc.output;
            if (team_.isOther(t)) {
              for (RobotId q = 0; q < n_; ++q)
                if (q != r && inputsProducible(r, s, q)) set(r, t, q);
            } else if (team_.isRelational(s, Role::None)) {
              for (RobotId q = 0; q < n_; ++q)
                if (q != r && inputsProducible(r, s, q)) set(r, t, r);
            } else if (inputsProducible(r, s, kNoId)) {
              set(r, t, r);
            }
            continue;
          }
          const TypeId t = sc.receive;
          for (RobotId q = 0; q < n_; ++q) {  // q: subject of the transmitted information
            if (team_.isOther(t) ? q == r : q != r) continue;
            for (RobotId j = 0; j < n_; ++j) {
              if (j == r || !team_.hasSchema(j, s)) continue;
              if (team_.isOther(sc.send) ? j == q : j != q) continue;
              if (producible(j, sc.send, q)) set(r, t, q);
            }
          }
        }
      }
    }
  }

  // ---- graph state
  RobotId outputSubject(std::uint32_t i) const {
    const SchemaInstance& v = sol_.nodes[i];
    return team_.isOther(team_.outputOf(v.schema, v.role)) ? v.about : v.robot;
  }

  /// Whether `to` is reachable from `from` along edges (a new edge to -> from would close a cycle).
  bool reaches(NodeRef from, std::uint32_t to) {
    if (from.isGoal()) return false;
    stamp_.resize(sol_.nodes.size(), 0);
    ++epoch_;
    std::vector<std::uint32_t>& stack = scratch_;
    stack.assign(1, from.index);
    stamp_[from.index] = epoch_;
    while (!stack.empty()) {
      const auto v = stack.back();
      stack.pop_back();
      if (v == to) return true;
      for (auto w : out_[v])
        if (stamp_[w] != epoch_) stamp_[w] = epoch_, stack.push_back(w);
    }
    return false;
  }

  double sensorCostIfAdded(RobotId r, SchemaId s) const {
    double c = team_.schema(s).cost;
    for (SensorId x : team_.schema(s).sensors)
      if (sensorCount_[r][x] == 0) c += team_.sensor(x).cost;
    return c;
  }

  std::uint32_t addNode(const SchemaInstance& v) {
    const auto id = sol_.add(v);
    // Lists of undone nodes are kept, emptied, for the next node: no allocation per step.
    if (out_.size() <= id) out_.resize(id + 1), in_.resize(id + 1);
    out_[id].clear();
    in_[id].clear();
    const Schema& s = team_.schema(v.schema);
    cost_ += s.cost;
    for (SensorId x : s.sensors)
      if (sensorCount_[v.robot][x]++ == 0) cost_ += team_.sensor(x).cost;
    return id;
  }

  void addEdge(std::uint32_t from, NodeRef to, TypeId t) {
    sol_.connect(NodeRef::instance(from), to, t);
    if (to.isGoal()) {
      goalIn_[to.index].push_back(from);
      return;
    }
    out_[from].push_back(to.index);
    in_[to.index].push_back(from);
    const SchemaInstance& a = sol_.nodes[from];
    const SchemaInstance& b = sol_.nodes[to.index];
    if (a.role == Role::Send && b.role == Role::Receive && linkCount_[a.robot][b.robot]++ == 0) ++targets_[a.robot];
  }

  Mark mark() const { return {sol_.nodes.size(), sol_.edges.size(), open_.size(), cost_}; }

  void undo(const Mark& m) {
    while (sol_.edges.size() > m.edges) {
      const SolutionEdge e = sol_.edges.back();
      sol_.edges.pop_back();
      if (e.to.isGoal()) {
        goalIn_[e.to.index].pop_back();
        continue;
      }
      out_[e.from.index].pop_back();
      in_[e.to.index].pop_back();
      const SchemaInstance& a = sol_.nodes[e.from.index];
      const SchemaInstance& b = sol_.nodes[e.to.index];
      if (a.role == Role::Send && b.role == Role::Receive && --linkCount_[a.robot][b.robot] == 0) --targets_[a.robot];
    }
    while (sol_.nodes.size() > m.nodes) {
      const SchemaInstance v = sol_.nodes.back();
      sol_.nodes.pop_back();
      for (SensorId x : team_.schema(v.schema).sensors) --sensorCount_[v.robot][x];
    }
    open_.resize(m.open);
    cost_ = m.cost;
  }

  std::uint32_t existing(const Key& k) const {
    // A graph holds a few dozen nodes: a scan beats a tree's allocations.
    for (std::uint32_t i = 0; i < sol_.nodes.size(); ++i) {
      const SchemaInstance& v = sol_.nodes[i];
      if (Key{v.robot, v.schema, v.role, v.about} == k) return i;
    }
    return kNoId;
  }

  // ---- the ways to feed a demand
  void options(const Demand& d, std::vector<Option>& out) {
    out.clear();
    const RobotId r = d.robot;
    const TypeId t = d.type;
    auto subjectOk = [&](RobotId s) { return d.subject == kAnyOther ? s != r : s == d.subject; };
    // (1) an existing node on r with output t about the subject.
    for (std::uint32_t i = 0; i < sol_.nodes.size(); ++i) {
      const SchemaInstance& v = sol_.nodes[i];
      if (v.robot != r || v.role == Role::Send || team_.outputOf(v.schema, v.role) != t) continue;
      if (!subjectOk(outputSubject(i)) || reaches(d.consumer, i)) continue;
      out.push_back({Kind::Reuse, i});
    }
    for (SchemaId s : team_.schemasOf(r)) {
      const Schema& sc = team_.schema(s);
      if (!sc.isCommunication() && sc.output == t) {
        // (2) a new plain instance on r, for every admissible partner.
        auto consider = [&](RobotId partner) {
          if (existing({r, s, Role::None, partner}) != kNoId) return;  // that is case (1)
          if (!inputsProducible(r, s, partner)) return;
          out.push_back({Kind::Plain, kNoId, s, partner, kNoId, kNoId, sensorCostIfAdded(r, s)});
        };
        if (team_.isOther(t)) {
          for (RobotId q = 0; q < n_; ++q)
            if (q != r && subjectOk(q)) consider(q);
        } else if (subjectOk(r)) {
          if (team_.isRelational(s, Role::None)) {
            for (RobotId q = 0; q < n_; ++q)
              if (q != r) consider(q);
          } else {
            consider(kNoId);
          }
        }
      } else if (sc.isCommunication() && sc.receive == t) {
        // (3) a new receive node on r, fed by a link from every admissible sender.
        for (RobotId q = 0; q < n_; ++q) {  // q: subject of the transmitted information
          if (team_.isOther(t) ? (q == r || !subjectOk(q)) : (q != r || !subjectOk(r))) continue;
          const RobotId recvAbout = team_.isOther(t) ? q : kNoId;
          if (existing({r, s, Role::Receive, recvAbout}) != kNoId) continue;  // that is case (1)
          for (RobotId j = 0; j < n_; ++j) {
            if (j == r || !team_.hasSchema(j, s)) continue;
            if (team_.isOther(sc.send) ? j == q : j != q) continue;
            if (linkCount_[j][r] == 0 && targets_[j] >= team_.limits().maxHelp) continue;  // MTH
            const RobotId sendAbout = team_.isOther(sc.send) ? q : kNoId;
            const std::uint32_t send = existing({j, s, Role::Send, sendAbout});
            double estimate = sensorCostIfAdded(r, s);
            if (send != kNoId) {
              if (reaches(d.consumer, send)) continue;  // send -> receive -> consumer would close a cycle
            } else {
              if (!producible(j, sc.send, q)) continue;
              estimate += sensorCostIfAdded(j, s);
            }
            out.push_back({Kind::Receive, send, s, recvAbout, j, q, estimate});
          }
        }
      }
    }
    std::stable_sort(out.begin(), out.end(), [](const Option& a, const Option& b) { return a.estimate < b.estimate; });
  }

  void apply(const Demand& d, const Option& o) {
    switch (o.kind) {
      case Kind::Reuse: addEdge(o.node, d.consumer, d.type); return;
      case Kind::Plain: {
        const auto id = addNode({d.robot, o.schema, Role::None, o.about});
        addEdge(id, d.consumer, d.type);
        for (TypeId in : team_.schema(o.schema).inputs)
          open_.push_back({NodeRef::instance(id), in, team_.isOther(in) ? o.about : d.robot, d.robot});
        return;
      }
      case Kind::Receive: {
        const Schema& c = team_.schema(o.schema);
        std::uint32_t send = o.node;
        if (send == kNoId) {
          send = addNode({o.sender, o.schema, Role::Send, team_.isOther(c.send) ? o.transmitted : kNoId});
          open_.push_back({NodeRef::instance(send), c.send, o.transmitted, o.sender});
        }
        const auto recv = addNode({d.robot, o.schema, Role::Receive, o.about});
        addEdge(send, NodeRef::instance(recv), c.send);
        addEdge(recv, d.consumer, d.type);
        return;
      }
    }
  }

  /// MSS: ancestries only grow, so a goal drawing on too many robots already is final.
  bool subteamBroken() {
    const int limit = team_.limits().maxSubteam;
    for (RobotId g = 0; g < n_; ++g) {
      if (goalIn_[g].empty()) continue;
      Mask robots = bit(g);
      stamp_.resize(sol_.nodes.size(), 0);
      ++epoch_;
      std::vector<std::uint32_t>& stack = scratch_;
      stack.clear();
      for (auto v : goalIn_[g])
        if (stamp_[v] != epoch_) stamp_[v] = epoch_, stack.push_back(v);
      while (!stack.empty()) {
        const auto v = stack.back();
        stack.pop_back();
        robots |= bit(sol_.nodes[v].robot);
        for (auto u : in_[v])
          if (stamp_[u] != epoch_) stamp_[u] = epoch_, stack.push_back(u);
      }
      if (std::popcount(robots) > limit) return true;
    }
    return false;
  }

  bool costExceeded() const {
    if (!res_.best) return false;
    const double b = res_.figures.cost;
    return cost_ > b + 1e-9 * std::max({1.0, std::fabs(b), std::fabs(cost_)});
  }

  void candidate() {
    ++res_.candidates;
    const ValidationReport report = validate(p_, sol_);
    if (!report.valid()) {
      ++res_.rejected;
      return;
    }
    // Under a task's min_success a target whose closure is too unreliable is not served:
    // that graph counts when its served robots are the targets (searched by themselves).
    if (report.figures.assigned.size() != want_) return;
    if (!res_.best || isBetter(report.figures, res_.figures)) {
      res_.best = sol_;
      res_.figures = report.figures;
    }
  }

  void dfs() {
    if (stopped_) return;
    if (++res_.explored > budget_) {
      stopped_ = true;
      res_.exhausted = false;
      return;
    }
    if (open_.empty()) {
      candidate();
      return;
    }
    // Branch on the most constrained demand; one that nothing can feed ends the branch
    // (options never come back: cycles, links and existing keys only accumulate).
    std::vector<Option> chosen, tmp;
    std::size_t k = 0;
    for (std::size_t i = 0; i < open_.size(); ++i) {
      options(open_[i], tmp);
      if (tmp.empty()) return;
      if (i == 0 || tmp.size() < chosen.size()) {
        chosen.swap(tmp);
        k = i;
      }
      if (chosen.size() == 1) break;
    }
    const Demand d = open_[k];
    open_[k] = open_.back();
    open_.pop_back();
    for (const Option& o : chosen) {
      const Mark m = mark();
      apply(d, o);
      if (!costExceeded() && !subteamBroken()) dfs();
      undo(m);
      if (stopped_) break;
    }
    open_.push_back(d);
    std::swap(open_[k], open_.back());
  }

  const Problem& p_;
  const Team& team_;
  RobotId n_;
  std::uint64_t budget_;
  BruteForceResult& res_;
  bool stopped_ = false;

  std::size_t types_ = 0;
  std::vector<char> prod_;

  TeamSolution sol_;
  std::vector<std::vector<std::uint32_t>> out_, in_, goalIn_;
  std::vector<std::vector<int>> sensorCount_, linkCount_;
  std::vector<int> targets_;
  std::size_t want_ = 0;  // robots of the current targets
  double cost_ = 0.0;
  std::vector<Demand> open_;

  std::vector<std::uint32_t> stamp_, scratch_;
  std::uint32_t epoch_ = 0;
};

}  // namespace

BruteForceResult bruteForceOptimum(const Problem& problem, bool requireComplete, std::uint64_t budget) {
  BruteForceResult result;
  const auto n = static_cast<int>(problem.team.robotCount());
  Search search(problem, budget, result);
  if (n > 0) {
    for (int size = n; size >= (requireComplete ? n : 1); --size) {
      for (Mask targets = 0; targets < (Mask{1} << n) && !search.stopped(); ++targets)
        if (std::popcount(targets) == size) search.run(targets);
      if (result.best || search.stopped()) break;
    }
  }
  if (!result.best && !requireComplete) {
    result.best = TeamSolution{};  // the empty solution is valid and serves no robot
    result.figures = computeFigures(problem, *result.best);
  }
  return result;
}

}  // namespace sbcorla::test
