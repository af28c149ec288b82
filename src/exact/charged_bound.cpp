#include "charged_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "charge_candidates.hpp"
#include "sbcorla/util/memory.hpp"
#include "team_orbits.hpp"

namespace sbcorla::detail {

void ChargedBoundParams::validate() const {
  if (rules.empty()) throw std::invalid_argument("charged bound: rules must name at least one charge rule");
  if (acyclicRules < 0)
    throw std::invalid_argument("charged bound: acyclicRules must be >= 0, not " + std::to_string(acyclicRules));
  if (lagrangianIterations < 0)
    throw std::invalid_argument("charged bound: lagrangianIterations must be >= 0, not " +
                                std::to_string(lagrangianIterations));
  if (upperBound && !(std::isfinite(*upperBound) && *upperBound >= 0))
    throw std::invalid_argument("charged bound: upperBound must be finite and >= 0, not " +
                                std::to_string(*upperBound));
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// The step factor below which the subgradient steps stop (after five halvings).
constexpr double kSmallestStep = 0.05;

/// One robot model: robot `robot` of `problem` (the whole team or an orbit's reduced one),
/// standing for `robots` of the original team.
struct Subproblem {
  std::shared_ptr<const Problem> problem;
  std::shared_ptr<const ChargeCandidates> candidates;
  RobotId robot = kNoId;
  std::vector<RobotId> robots;
  std::vector<std::uint32_t> orbitOf;  ///< the original orbit of each robot of `problem` (kNoId: none)
};

struct Evaluation {
  double total = -kInfinity;
  std::vector<double> values;       ///< per subproblem
  std::vector<double> senderCount;  ///< links asked of each orbit, weighted by the robots
  bool complete = true;
};

class Bound {
 public:
  Bound(const Problem& p, const Termination* stop, const ChargedBoundParams& params)
      : p_(p), stop_(stop), params_(params), orbits_(robotOrbits(p.team)) {}

  ChargedBound run() {
    ChargedBound b;
    if (!buildSubproblems(b)) {
      b.complete = false;
      b.perRobot.assign(p_.team.robotCount(), 0.0);
      return b;
    }
    // Every rule without the cycle rows first (one quick model per orbit), then the most
    // promising ones with them (cycles can take a dozen rounds of rows).
    std::vector<std::pair<double, std::size_t>> ranked;
    Evaluation best;
    for (std::size_t k = 0; k < params_.rules.size(); ++k) {
      Evaluation e = evaluate(params_.rules[k], nullptr, false, b);
      ranked.emplace_back(-e.total, k);
      if (e.total > best.total) best = std::move(e), b.rule = static_cast<int>(k);
      if (std::isinf(best.total) && best.total > 0) break;  // some robot cannot be served
    }
    std::stable_sort(ranked.begin(), ranked.end());
    if (params_.acyclic && std::isfinite(best.total))
      for (std::size_t r = 0; r < ranked.size() && r < static_cast<std::size_t>(params_.acyclicRules); ++r) {
        Evaluation e = evaluate(params_.rules[ranked[r].second], nullptr, true, b);
        if (e.total > best.total) best = std::move(e), b.rule = static_cast<int>(ranked[r].second);
      }
    const std::vector<double> zero(orbits_.members.size(), 0.0);
    std::vector<double> bestPrices = zero;
    if (params_.lagrangianIterations > 0 && std::isfinite(best.total) && best.complete) {
      const double before = best.total;
      subgradient(params_.rules[static_cast<std::size_t>(b.rule)], best, bestPrices, b);
      b.priceGain = std::max(0.0, best.total - before);
    }
    b.cost = std::max(0.0, best.total);
    b.complete = best.complete && !stopped_;
    b.perRobot.assign(p_.team.robotCount(), 0.0);
    for (std::size_t s = 0; s < subs_.size(); ++s)
      for (RobotId r : subs_[s].robots)
        b.perRobot[r] = best.values[s] - p_.team.limits().maxHelp * bestPrices[orbits_.of[r]];
    return b;
  }

 private:
  /// False when the candidates could not all be listed.
  bool buildSubproblems(ChargedBound& b) {
    if (!params_.orbits) {
      auto problem = std::shared_ptr<const Problem>(&p_, [](const Problem*) {});
      auto candidates = std::make_shared<const ChargeCandidates>(p_, stop_);
      if (!candidates->complete()) {
        b.stoppedBy = candidates->stoppedBy();
        return false;
      }
      std::vector<std::uint32_t> orbitOf = orbits_.of;
      for (RobotId r = 0; r < p_.team.robotCount(); ++r) subs_.push_back({problem, candidates, r, {r}, orbitOf});
      return true;
    }
    // Larger orbits first: a run stopped early has the robots that weigh most.
    std::vector<std::size_t> order(orbits_.members.size());
    for (std::size_t o = 0; o < order.size(); ++o) order[o] = o;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) {
      return orbits_.members[a].size() > orbits_.members[c].size();
    });
    for (std::size_t o : order) {
      // Stopped while building (C at 1,000 robots has a thousand orbits): the orbits left
      // count 0, the others still bound.
      if (stop_ && stop_->checkInherited()) {
        stopped_ = true;
        break;
      }
      const RobotId j = orbits_.members[o].front();
      ReducedTeam reduced = reducedTeamFor(p_, orbits_, j);
      Subproblem s;
      s.robot = reduced.robot;
      s.robots = orbits_.members[o];
      for (RobotId r : reduced.original) s.orbitOf.push_back(r == kNoId ? kNoId : orbits_.of[r]);
      s.problem = std::make_shared<const Problem>(std::move(reduced.problem));
      s.candidates = std::make_shared<const ChargeCandidates>(*s.problem, stop_);
      if (s.candidates->stoppedBy() == StopReason::MemoryLimit) {
        b.stoppedBy = s.candidates->stoppedBy();
        return false;
      }
      if (!s.candidates->complete()) {
        stopped_ = true;
        break;
      }
      subs_.push_back(std::move(s));
    }
    return true;
  }

  /// The bound of one rule at the given prices per orbit (null: no link columns), with or
  /// without the cycle rows.
  Evaluation evaluate(const ChargeRule& rule, const std::vector<double>* prices, bool acyclic, ChargedBound& b) {
    Evaluation e;
    e.total = 0;
    e.senderCount.assign(orbits_.members.size(), 0.0);
    for (const Subproblem& s : subs_) {
      if (stop_ && stop_->checkInherited()) {
        e.complete = false;
        e.values.push_back(0);
        continue;
      }
      std::vector<double> linkPrice;
      if (prices)
        for (std::uint32_t o : s.orbitOf) linkPrice.push_back(o == kNoId ? 0.0 : (*prices)[o]);
      const RobotMinimum m = chargedRobotMinimum(*s.problem, *s.candidates, s.robot, rule, linkPrice, acyclic, stop_);
      ++b.models;
      e.values.push_back(m.value);
      const double weight = static_cast<double>(s.robots.size());
      e.total += weight * m.value;
      for (RobotId sender : m.senders)
        if (s.orbitOf[sender] != kNoId) e.senderCount[s.orbitOf[sender]] += weight;
    }
    if (prices)
      for (std::size_t o = 0; o < orbits_.members.size(); ++o)
        e.total -= p_.team.limits().maxHelp * static_cast<double>(orbits_.members[o].size()) * (*prices)[o];
    return e;
  }

  /// Raises the prices of the orbits whose links the minima overuse (Polyak steps towards
  /// the known cost, halved when they stop helping); keeps the best bound.
  void subgradient(const ChargeRule& rule, Evaluation& best, std::vector<double>& bestPrices, ChargedBound& b) {
    const double mth = p_.team.limits().maxHelp;
    std::vector<double> prices = bestPrices;
    Evaluation current = evaluate(rule, &prices, params_.acyclic, b);  // with the links it asks for
    if (!current.complete) return;
    if (current.total > best.total) best = current;
    double theta = 1;
    int stale = 0;
    for (int it = 0; it < params_.lagrangianIterations; ++it) {
      std::vector<double> g(prices.size());
      double norm = 0;
      for (std::size_t o = 0; o < g.size(); ++o) {
        g[o] = current.senderCount[o] - mth * static_cast<double>(orbits_.members[o].size());
        if (prices[o] <= 0 && g[o] < 0) g[o] = 0;  // projected: a price stays at 0
        norm += g[o] * g[o];
      }
      if (norm == 0) return;  // every sender within MTH: the prices cannot help here
      // Towards the known cost, or else half above the best bound so far (a step too long
      // costs an evaluation; too short ones, many: D's prices climb from 0 to 4).
      const double target = params_.upperBound ? *params_.upperBound : 1.5 * best.total + 1;
      if (target <= best.total + 1e-9) return;
      const double step = theta * (target - current.total) / norm;
      for (std::size_t o = 0; o < g.size(); ++o) prices[o] = std::max(0.0, prices[o] + step * g[o]);
      current = evaluate(rule, &prices, params_.acyclic, b);
      ++b.lagrangianIterations;
      if (!current.complete) return;
      if (current.total > best.total + 1e-9) {
        best = current, bestPrices = prices, stale = 0;
      } else if (++stale >= 3) {
        theta /= 2, stale = 0;
        if (theta < kSmallestStep) return;  // no longer moving the bound
      }
    }
  }

  const Problem& p_;
  const Termination* stop_;
  const ChargedBoundParams& params_;
  RobotOrbits orbits_;
  std::vector<Subproblem> subs_;
  bool stopped_ = false;  // some orbits have no model (they count 0)
};

}  // namespace

ChargedBound chargedCostLowerBound(const Problem& problem, const Termination* stop, const ChargedBoundParams& params) {
  params.validate();
  ChargedBound b = Bound(problem, stop, params).run();
  releaseFreedMemory();  // the candidates' maps: many small nodes the allocator would keep
  return b;
}

}  // namespace sbcorla::detail
