#include "sbcorla/exact/flow_enumeration.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <unordered_map>

#include <fmt/format.h>

namespace sbcorla {

namespace {

constexpr RobotId kAny = kNoId - 1;  // a goal's `other` input: about any robot but its own

struct Result {
  std::vector<Flow> flows;
  std::vector<std::uint64_t> deps;  // items in progress above that cut this result
  std::vector<RobotId> path;        // robots of the items in progress when it was computed
};

class Enumerator {
 public:
  Enumerator(const Problem& p, const FlowLimits& limits, const Termination* stop, FlowSet& out)
      : p_(p), team_(p.team), n_(static_cast<RobotId>(p.team.robotCount())), limits_(limits), stop_(stop), out_(out) {}

  void run() {
    out_.flows.assign(n_, std::vector<std::vector<Flow>>(p_.task.required.size()));
    const bool probed = n_ > limits_.probeAbove && limits_.probeRobots > 0;
    if (limits_.probeOnly && !probed) return;
    const auto probe = static_cast<RobotId>(std::min<std::size_t>(n_, limits_.probeRobots));
    const auto started = Termination::Clock::now();
    // The probe's robots may take their share of the time, no more: past it the whole
    // cannot finish either, and the rest of the time is the other phases'.
    if (probed && stop_)
      if (const auto left = stop_->remainingSeconds())
        probeDeadline_ = started + std::chrono::duration_cast<Termination::Clock::duration>(
                                       std::chrono::duration<double>(*left * probe / n_));
    bool judged = false;
    for (RobotId r = 0; r < n_ && !stopped_; ++r) {
      if (probed && r == probe) {
        judged = true;
        probeDeadline_.reset();
        judgeProbe(r, std::chrono::duration<double>(Termination::Clock::now() - started).count());
        if (stopped_ || limits_.probeOnly) break;
      }
      for (std::size_t k = 0; k < p_.task.required.size() && !stopped_; ++k) {
        const TypeId t = p_.task.required[k];
        out_.flows[r][k] = demand(r, t, team_.isOther(t) ? kAny : r).flows;
        for (const Flow& f : out_.flows[r][k]) keptBytes_ += flowBytes(f);
        if (keptBytes_ + kPlacedBytes * out_.placed.size() > limits_.bytes) stopped_ = true;
      }
    }
    // A probe cut short (by the termination or a limit) is a probe that did not fit.
    if (probed && !judged && n_ > probe && stopped_) judgeProbe(0, 0);
    if (stopped_ || limits_.probeOnly) out_.complete = false;
  }

 private:
  // ---- the probe -------------------------------------------------------------------
  /// Bytes of a flow kept: its two vectors and their elements.
  static std::uint64_t flowBytes(const Flow& f) {
    return sizeof(Flow) + 2 * kAllocationBytes + sizeof(std::uint32_t) * f.placed.size() +
           sizeof(RobotId) * f.robots.size();
  }
  static constexpr std::uint64_t kAllocationBytes = 16;  // malloc's header per vector
  static constexpr std::uint64_t kPlacedBytes = 300;     // a placed node, its feeds and its key

  /// After the first `done` robots (in `seconds`): whether the whole team's enumeration,
  /// extrapolated (each robot's flows are its own, so they grow with the robots), passes a
  /// limit; if so it stops with the reason. done == 0: the probe itself did not finish.
  void judgeProbe(RobotId done, double seconds) {
    if (done == 0) {
      out_.skipped = fmt::format("the first {} robots alone took more than their share of the time, or passed a limit",
                                 limits_.probeRobots);
      stopped_ = true;
      return;
    }
    const double scale = static_cast<double>(n_) / done;
    std::uint64_t bytes = 0;
    for (RobotId r = 0; r < done; ++r)
      for (const auto& perType : out_.flows[r])
        for (const Flow& f : perType) bytes += flowBytes(f);
    const double placed = scale * static_cast<double>(out_.placed.size());
    const double projectedBytes = scale * static_cast<double>(bytes + kPlacedBytes * out_.placed.size());
    const double projectedSeconds = scale * seconds;
    const auto limit = stop_ ? stop_->remainingSeconds() : std::nullopt;
    const std::string from = fmt::format("extrapolated from the first {} robots", done);
    const auto gb = [](double b) { return b / (1024.0 * 1024.0 * 1024.0); };
    if (placed > static_cast<double>(limits_.total))
      out_.skipped = fmt::format("about {:.2g} placed nodes at {} robots ({}), more than max_placed {}", placed, n_,
                                 from, limits_.total);
    else if (projectedBytes > static_cast<double>(limits_.bytes))
      out_.skipped = fmt::format("about {:.2f} GB of flows at {} robots ({}), more than max_flow_bytes {}",
                                 gb(projectedBytes), n_, from, limits_.bytes);
    else if (limits_.budgetBytes && projectedBytes > static_cast<double>(*limits_.budgetBytes))
      out_.skipped = fmt::format("about {:.2f} GB of flows at {} robots ({}), more than the {:.2f} GB of memory left",
                                 gb(projectedBytes), n_, from, gb(static_cast<double>(*limits_.budgetBytes)));
    else if (limit && projectedSeconds > *limit)
      out_.skipped =
          fmt::format("about {:.1f} s at {} robots ({}), more than its {:.1f} s", projectedSeconds, n_, from, *limit);
    if (!out_.skipped.empty()) stopped_ = true;
  }

  // ---- tables ----------------------------------------------------------------------
  std::uint32_t instanceId(const SchemaInstance& i) {
    const auto key = std::make_tuple(i.robot, i.schema, i.role, i.about);
    const auto [it, added] = instanceIds_.try_emplace(key, static_cast<std::uint32_t>(out_.instances.size()));
    if (added) out_.instances.push_back(i);
    return it->second;
  }

  std::uint32_t place(std::uint32_t instance, std::vector<std::uint32_t> feeds) {
    std::vector<std::uint32_t> key{instance};
    key.insert(key.end(), feeds.begin(), feeds.end());
    const auto [it, added] = placedIds_.try_emplace(key, static_cast<std::uint32_t>(out_.placed.size()));
    if (added) {
      out_.placed.push_back({instance, std::move(feeds)});
      if (out_.placed.size() > limits_.total) stopped_ = true;  // memory bound: stop, incomplete
    }
    return it->second;
  }

  [[nodiscard]] std::uint32_t instanceOf(std::uint32_t placed) const { return out_.placed[placed].instance; }

  /// The union of two flows, or nothing when an instance would be fed two ways or the
  /// robots exceed MSS.
  std::optional<Flow> merge(const Flow& a, const Flow& b) const {
    Flow m;
    std::size_t i = 0, j = 0;
    while (i < a.placed.size() || j < b.placed.size()) {
      if (j == b.placed.size() || (i < a.placed.size() && instanceOf(a.placed[i]) < instanceOf(b.placed[j]))) {
        m.placed.push_back(a.placed[i++]);
      } else if (i == a.placed.size() || instanceOf(b.placed[j]) < instanceOf(a.placed[i])) {
        m.placed.push_back(b.placed[j++]);
      } else {
        if (a.placed[i] != b.placed[j]) return std::nullopt;  // one instance, two feedings
        m.placed.push_back(a.placed[i]);
        ++i;
        ++j;
      }
    }
    std::set_union(a.robots.begin(), a.robots.end(), b.robots.begin(), b.robots.end(), std::back_inserter(m.robots));
    if (m.robots.size() > static_cast<std::size_t>(team_.limits().maxSubteam)) return std::nullopt;
    return m;
  }

  /// Adds the placed node on top of `f` (which holds its feeds): a new flow rooted at it.
  std::optional<Flow> crown(Flow f, std::uint32_t instance, std::vector<std::uint32_t> feeds) {
    const auto pos = std::lower_bound(f.placed.begin(), f.placed.end(), instance,
                                      [&](std::uint32_t pid, std::uint32_t inst) { return instanceOf(pid) < inst; });
    if (pos != f.placed.end() && instanceOf(*pos) == instance) return std::nullopt;  // its own ancestor
    // An item derived from itself (the stack cuts most; a memoised sub-flow can bring one).
    const std::uint64_t produced = itemOfInstance(instance);
    for (std::uint32_t pid : f.placed)
      if (itemOfInstance(instanceOf(pid)) == produced) return std::nullopt;
    const RobotId owner = out_.instances[instance].robot;
    const auto r = std::lower_bound(f.robots.begin(), f.robots.end(), owner);
    if (r == f.robots.end() || *r != owner) f.robots.insert(r, owner);
    if (!fits(f)) return std::nullopt;
    const std::uint32_t pid = place(instance, std::move(feeds));
    f.placed.insert(pos, pid);
    f.root = pid;
    if (!mthOk(f)) return std::nullopt;
    f.cost = flowCost(out_, team_, f);
    return f;
  }

  /// Whether a flow can still be part of a demand's flow: the robots with items in
  /// progress above it will all hold a node of that flow, so they count towards MSS.
  [[nodiscard]] bool fits(const Flow& f) const {
    std::size_t robots = pathSize_;
    for (RobotId j : f.robots)
      if (pathCount_[j] == 0) ++robots;
    return robots <= static_cast<std::size_t>(team_.limits().maxSubteam);
  }

  /// Counts a unit of work; true once the termination has fired (then everything unwinds).
  bool tick() {
    if ((++out_.combinations & 255u) == 0 && stop_ &&
        (stop_->shouldStop(0) || stop_->memoryPressure() ||
         (probeDeadline_ && Termination::Clock::now() >= *probeDeadline_)))
      stopped_ = true;
    return stopped_;
  }

  [[nodiscard]] bool mthOk(const Flow& f) const {
    std::map<RobotId, std::set<RobotId>> to;
    for (std::uint32_t pid : f.placed) {
      const SchemaInstance& i = out_.instances[instanceOf(pid)];
      if (i.role != Role::Receive) continue;
      const RobotId from = out_.instances[instanceOf(out_.placed[pid].feeds.front())].robot;
      to[from].insert(i.robot);
      if (to[from].size() > static_cast<std::size_t>(team_.limits().maxHelp)) return false;
    }
    return true;
  }

  void keepBest(std::vector<Flow>& flows) {
    std::sort(flows.begin(), flows.end(),
              [](const Flow& a, const Flow& b) { return std::tie(a.cost, a.placed) < std::tie(b.cost, b.placed); });
    flows.erase(std::unique(flows.begin(), flows.end(),
                            [](const Flow& a, const Flow& b) { return a.root == b.root && a.placed == b.placed; }),
                flows.end());
    if (flows.size() > limits_.perDemand) {
      flows.resize(limits_.perDemand);
      out_.complete = false;
    }
  }

  // ---- derivations -----------------------------------------------------------------
  [[nodiscard]] std::uint64_t item(RobotId robot, TypeId type, RobotId subject, bool sent) const {
    const std::uint64_t types = team_.infoTypes().size();
    return (((std::uint64_t{robot} * types + type) * (n_ + 1u) + subject) << 1) | (sent ? 1u : 0u);
  }

  /// The item an instance produces (its output, what it sends, or what it receives).
  [[nodiscard]] std::uint64_t itemOf(const SchemaInstance& i) const {
    const Schema& schema = team_.schema(i.schema);
    if (i.role == Role::Receive) return item(i.robot, schema.receive, i.about == kNoId ? i.robot : i.about, false);
    const TypeId t = i.role == Role::Send ? schema.send : schema.output;
    return item(i.robot, t, team_.isOther(t) ? i.about : i.robot, i.role == Role::Send);
  }
  /// The same by instance id, cached (checked for every node of every flow crowned).
  [[nodiscard]] std::uint64_t itemOfInstance(std::uint32_t instance) {
    if (instance >= instanceItems_.size()) instanceItems_.resize(out_.instances.size(), kNoItem);
    std::uint64_t& it = instanceItems_[instance];
    if (it == kNoItem) it = itemOf(out_.instances[instance]);
    return it;
  }

  static void addDeps(std::vector<std::uint64_t>& to, const std::vector<std::uint64_t>& from) {
    for (auto d : from)
      if (std::find(to.begin(), to.end(), d) == to.end()) to.push_back(d);
  }

  [[nodiscard]] bool valid(const Result& r) const {
    for (auto d : r.deps)
      if (std::find(stack_.begin(), stack_.end(), d) == stack_.end()) return false;
    // Computed with these robots on the path, it holds every flow that fits in MSS together
    // with them, hence with any superset of them.
    for (RobotId j : r.path)
      if (pathCount_[j] == 0) return false;
    return true;
  }

  // A flow holds a node of every robot whose item is in progress above it, so a chain that
  // reaches more than MSS robots can have no flow: it is cut before it is explored.
  [[nodiscard]] std::vector<RobotId> path() const {
    std::vector<RobotId> robots;
    for (RobotId j = 0; j < n_; ++j)
      if (pathCount_[j] > 0) robots.push_back(j);
    return robots;
  }
  bool enter(RobotId h) {
    if (pathCount_[h] == 0 && pathSize_ >= static_cast<std::size_t>(team_.limits().maxSubteam)) return false;
    if (pathCount_[h]++ == 0) ++pathSize_;
    return true;
  }
  void leave(RobotId h) {
    if (--pathCount_[h] == 0) --pathSize_;
  }

  /// Flows whose root is held by robot h, has type t and is about q (kAny: any robot but h).
  Result demand(RobotId h, TypeId t, RobotId q) {
    Result res;
    if (tick()) return res;
    for (SchemaId s : team_.schemasOf(h)) {
      const Schema& schema = team_.schema(s);
      if (schema.isCommunication()) {
        if (schema.receive != t) continue;
        const bool recvOther = team_.isOther(schema.receive);
        if (!recvOther) {
          if (q == h) absorb(res, receive(h, s, kNoId));
        } else {
          for (RobotId about = 0; about < n_; ++about)
            if (about != h && (q == kAny || q == about)) absorb(res, receive(h, s, about));
        }
        continue;
      }
      if (schema.output != t) continue;
      if (!team_.isRelational(s, Role::None)) {
        if (q == h) absorb(res, node(h, s, Role::None, kNoId));
      } else if (team_.isOther(t)) {
        for (RobotId about = 0; about < n_; ++about)
          if (about != h && (q == kAny || q == about)) absorb(res, node(h, s, Role::None, about));
      } else if (q == h) {
        for (RobotId about = 0; about < n_; ++about)
          if (about != h) absorb(res, node(h, s, Role::None, about));
      }
    }
    keepBest(res.flows);
    return res;
  }

  void absorb(Result& into, Result&& part) {
    addDeps(into.deps, part.deps);
    std::move(part.flows.begin(), part.flows.end(), std::back_inserter(into.flows));
  }

  /// A plain or send node with every way to feed its inputs.
  Result node(RobotId h, SchemaId s, Role role, RobotId about) {
    if (tick()) return {};
    const std::uint64_t it = itemOf({h, s, role, team_.isRelational(s, role) ? about : kNoId});
    if (std::find(stack_.begin(), stack_.end(), it) != stack_.end()) return {{}, {it}, {}};
    const auto key = std::make_tuple(h, s, role, about);
    if (const auto m = memo_.find(key); m != memo_.end() && valid(m->second)) return m->second;
    Result res;
    res.path = path();
    if (!enter(h)) return res;
    stack_.push_back(it);
    const auto inputs = team_.inputsOf(s, role);
    // Cartesian product of the inputs' flows, with the roots chosen for each input.
    std::vector<std::pair<Flow, std::vector<std::uint32_t>>> partial{{Flow{}, {}}};
    for (TypeId in : inputs) {
      Result feed = demand(h, in, team_.isOther(in) ? about : h);
      addDeps(res.deps, feed.deps);
      std::vector<std::pair<Flow, std::vector<std::uint32_t>>> next;
      for (const auto& [f, roots] : partial)
        for (const Flow& g : feed.flows) {
          if (tick()) break;
          if (!fits(g)) continue;
          auto m = merge(f, g);
          if (!m) continue;
          auto r = roots;
          r.push_back(g.root);
          next.emplace_back(std::move(*m), std::move(r));
          if (next.size() > limits_.perDemand) break;
        }
      if (next.size() > limits_.perDemand) out_.complete = false;
      partial = std::move(next);
      if (partial.empty()) break;
    }
    const std::uint32_t instance = instanceId({h, s, role, team_.isRelational(s, role) ? about : kNoId});
    for (auto& [f, roots] : partial) {
      if (tick()) break;
      if (auto crowned = crown(std::move(f), instance, std::move(roots))) res.flows.push_back(std::move(*crowned));
    }
    stack_.pop_back();
    leave(h);
    res.deps.erase(std::remove(res.deps.begin(), res.deps.end(), it), res.deps.end());
    keepBest(res.flows);
    memo_[key] = res;
    return res;
  }

  /// A receive node of channel c on h (about `about` for an `other` receive type), fed by
  /// the link rule of spec section 3.
  Result receive(RobotId h, SchemaId c, RobotId about) {
    const Schema& schema = team_.schema(c);
    const bool sendOther = team_.isOther(schema.send);
    const std::uint64_t it = itemOf({h, c, Role::Receive, about});
    if (std::find(stack_.begin(), stack_.end(), it) != stack_.end()) return {{}, {it}, {}};
    if (!enter(h)) return {};
    stack_.push_back(it);
    Result res;
    const std::uint32_t instance = instanceId({h, c, Role::Receive, about});
    for (RobotId j = 0; j < n_; ++j) {
      if (tick()) break;
      if (j == h || !team_.hasSchema(j, c)) continue;
      RobotId sendAbout = kNoId;
      if (about == kNoId) {  // receive type self: the transmitted information is about h
        if (!sendOther) continue;
        sendAbout = h;
      } else if (!sendOther) {  // the sender's own information, so the sender is `about`
        if (j != about) continue;
      } else {
        if (j == about) continue;
        sendAbout = about;
      }
      Result sends = node(j, c, Role::Send, sendAbout);
      addDeps(res.deps, sends.deps);
      for (Flow& f : sends.flows) {
        if (tick()) break;
        const std::uint32_t sendRoot = f.root;
        if (auto crowned = crown(std::move(f), instance, {sendRoot})) res.flows.push_back(std::move(*crowned));
      }
    }
    stack_.pop_back();
    leave(h);
    res.deps.erase(std::remove(res.deps.begin(), res.deps.end(), it), res.deps.end());
    keepBest(res.flows);
    return res;
  }

  const Problem& p_;
  const Team& team_;
  RobotId n_;
  FlowLimits limits_;
  const Termination* stop_;
  bool stopped_ = false;
  std::uint64_t keptBytes_ = 0;                                  // of the flows kept in out_.flows
  std::optional<Termination::Clock::time_point> probeDeadline_;  // while the probe runs
  FlowSet& out_;
  std::map<std::tuple<RobotId, SchemaId, Role, RobotId>, std::uint32_t> instanceIds_;
  std::map<std::vector<std::uint32_t>, std::uint32_t> placedIds_;
  std::map<std::tuple<RobotId, SchemaId, Role, RobotId>, Result> memo_;
  std::vector<std::uint64_t> stack_;
  static constexpr std::uint64_t kNoItem = ~std::uint64_t{0};
  std::vector<std::uint64_t> instanceItems_;              // per instance id: itemOf, cached
  std::vector<int> pathCount_ = std::vector<int>(n_, 0);  // per robot: its items in progress
  std::size_t pathSize_ = 0;                              // robots with items in progress
};

}  // namespace

double flowCost(const FlowSet& fs, const Team& team, const Flow& flow) {
  double cost = 0;
  std::set<std::pair<RobotId, SensorId>> sensors;
  for (std::uint32_t pid : flow.placed) {
    const SchemaInstance& i = fs.instances[fs.placed[pid].instance];
    cost += team.schema(i.schema).cost;
    for (SensorId s : team.schema(i.schema).sensors)
      if (sensors.insert({i.robot, s}).second) cost += team.sensor(s).cost;
  }
  return cost;
}

FlowSet enumerateFlows(const Problem& problem, const FlowLimits& limits, const Termination* stop) {
  FlowSet out;
  Enumerator(problem, limits, stop, out).run();
  return out;
}

}  // namespace sbcorla
