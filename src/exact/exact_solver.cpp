#include "sbcorla/exact/exact_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "charged_bound.hpp"
#include "cost_unit.hpp"
#include "flow_model.hpp"
#include "flow_rounding.hpp"
#include "lagrangian_bound.hpp"
#include "milp.hpp"
#include "restricted_flows.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/incumbent.hpp"

namespace sbcorla {

const ParamTable<ExactParams>& exactParamTable() {
  static const ParamTable<ExactParams> table = [] {
    ParamTable<ExactParams> t("exact");
    t.add("gap", SBCORLA_FIELD(gap), between(0.0, 1.0, false, true),
          "relative cost gap at which CBC may stop (0: prove optimality)");
    t.add("max_flows", SBCORLA_FIELD(limits.perDemand), atLeast<std::size_t>(1),
          "flows enumerated per (robot, required type) at most", "flow limits");
    t.add("max_placed", SBCORLA_FIELD(limits.total), atLeast<std::size_t>(1), "placed nodes enumerated in all at most",
          "flow limits");
    t.add("max_flow_bytes", SBCORLA_FIELD(limits.bytes), atLeast<std::uint64_t>(1),
          "bytes of flows and placed nodes enumerated at most", "flow limits");
    t.add("enumeration_share", SBCORLA_FIELD(enumerationShare), between(0.0, 1.0, true),
          "of the time left, the most the flow enumeration may take", "enumeration share");
    t.addText("start", SBCORLA_FIELD(startFile), "a solution file to start from (empty: none)");
    t.add("lagrangian_share", SBCORLA_FIELD(lagrangianShare), between(0.0, 1.0),
          "of the time left, the most the Lagrangian bound may take (0: no bound)", "lagrangian share");
    t.add("lagrangian_iterations", SBCORLA_FIELD(lagrangianIterations), anyValue<std::uint64_t>(),
          "iterations of the Lagrangian bound at most");
    t.add("restricted_share", SBCORLA_FIELD(restrictedShare), between(0.0, 1.0),
          "of the time left, the most the restricted models may take (0: none)", "restricted share");
    t.add("restricted_flows", SBCORLA_FIELD(restrictedFlows), atLeast<std::uint64_t>(1),
          "flows per demand of the first restricted model", "restricted flows");
    return t;
  }();
  return table;
}

void ExactParams::validate() const { exactParamTable().check(*this); }

ExactSolver::ExactSolver(ExactParams params) : params_(std::move(params)) { params_.validate(); }

double completeCostLowerBound(const Problem& problem) {
  const Team& team = problem.team;
  double bound = 0;
  for (RobotId r = 0; r < team.robotCount(); ++r)
    for (TypeId k : problem.task.required) {
      double cheapest = std::numeric_limits<double>::infinity();
      for (SchemaId s : team.schemasOf(r)) {
        const Schema& schema = team.schema(s);
        if (schema.isCommunication() ? schema.receive == k : schema.output == k)
          cheapest = std::min(cheapest, schema.cost);
      }
      bound += cheapest;
    }
  return bound;
}

namespace {

using detail::FlowModel;

/// Flow nodes (nonzeros of the linking rows, roughly) above which an incomplete flow set
/// is not modelled: CBC cannot search it within a budget, and it proves nothing.
constexpr std::size_t kIncompleteModelNodes = 1000000;
/// Model nonzeros above which Clp's root LP does not finish within a minute here
/// (docs/exact.md): the Lagrangian bound and the restricted models then get the time.
constexpr std::size_t kLpOutOfReach = 400000;
/// Shares of the time left for the Lagrangian bound and the restricted models when the LP
/// is out of reach (CBC would add nothing).
constexpr double kLagrangianShareOutOfReach = 0.9;
constexpr double kRestrictedShareOutOfReach = 0.95;
/// Of the time left, the most the charged bound may take: with its cycle rows and MTH prices
/// it takes 0.2-7 s at 100-1,000 robots (docs/exact.md).
constexpr double kChargedShare = 0.5;
/// The same after a complete enumeration, where the flows' bounds come next.
constexpr double kChargedShareComplete = 0.1;
/// Robots from which the charged bound comes before the enumeration (with kChargedShare of
/// the whole time): from 100 robots the enumeration of A and B is never complete. (From 50,
/// D-50's proof took 7.17 s instead of 6.93 s: its flows are complete and prove it.)
constexpr std::size_t kChargedFirstRobots = 100;
/// Relative tolerances: a cutoff or a reduced-cost limit is moved by this much so that a
/// solution at the incumbent's objective is not cut off by rounding.
constexpr double kCutoffTolerance = 1e-7;
/// Two objectives this close (relative) are equal.
constexpr double kObjectiveTolerance = 1e-9;
/// Seconds CBC may take when the run has no time limit.
constexpr double kUnlimitedSeconds = 1e7;

double relativeSlack(double value, double tolerance) { return tolerance * std::max(1.0, std::abs(value)); }

/// Turns a lower bound on the stage-1 objective (cost - w * assigned) into bounds on
/// robots and cost: a solution serving a robots has objective in [-w a, -w a + w).
SolutionBound fromObjectiveBound(double objectiveBound, double w, std::size_t assigned, std::size_t robots) {
  SolutionBound b;
  const double upper = std::floor((w - objectiveBound) / w - kObjectiveTolerance);
  b.assignedUpper = static_cast<std::size_t>(std::clamp(upper, 0.0, static_cast<double>(robots)));
  if (b.assignedUpper <= assigned) {
    b.assignedUpper = assigned;
    b.costLower = std::max(0.0, objectiveBound + w * static_cast<double>(assigned));
  }
  return b;
}

/// One run of the exact solver, in the order of its phases.
class ExactRun {
 public:
  ExactRun(const ExactParams& params, const IncumbentSource& source, const Problem& problem,
           const Termination& termination, const ProgressFn& progress)
      : params_(params),
        source_(source),
        problem_(problem),
        termination_(termination),
        best_(problem, termination, progress),
        n_(problem.team.robotCount()),
        unit_(detail::costUnit(problem.team)) {}

  SolveResult run() {
    offerGivenStart();
    // On large teams the flows are rarely all enumerated and the charged bound is the one
    // that counts: it comes first, with its share of the whole time.
    const bool chargedFirst = n_ >= kChargedFirstRobots;
    if (chargedFirst) chargedBound(kChargedShare);
    enumerate();
    if (!chargedFirst) chargedBound(flows_.complete ? kChargedShareComplete : kChargedShare);
    collectStarts();
    buildModel();
    lagrangianPhase();
    stageOne();
    stageTwo();
    return conclude();
  }

 private:
  bool offer(const TeamSolution& s) {
    best_.setIterations(step_);
    return best_.offer(s);
  }
  [[nodiscard]] double objectiveOf(const SolutionFigures& f) const {
    return f.cost - model_->weight() * static_cast<double>(f.assigned.size());
  }
  [[nodiscard]] double secondsLeft() const { return termination_.remainingSeconds().value_or(kUnlimitedSeconds); }
  /// Whether there is time to load a model of `nonzeros` into CBC.
  [[nodiscard]] bool timeToLoad(std::size_t nonzeros) const {
    return detail::timeToLoad(termination_.remainingSeconds(), nonzeros);
  }

  /// Whether every instance of `flow` together meets the task's min_success (if any).
  [[nodiscard]] bool reliable(const Flow& flow) const {
    if (!problem_.task.minSuccess) return true;
    double p = 1;
    for (std::uint32_t placed : flow.placed) {
      const SchemaInstance& inst = flows_.instances[flows_.placed[placed].instance];
      p *= problem_.estimates.of(problem_.team, inst.robot, inst.schema);
    }
    return p >= *problem_.task.minSuccess - 1e-12;
  }

  /// Under a task's min_success, the flows that miss it leave the set (the starts' chosen
  /// ones become -1): a robot's goal closure is the union of its flows, so a flow below the
  /// floor serves no robot. (With several required types the model also bounds each
  /// robot's union: flow_model.cpp.)
  void dropUnreliable() {
    if (!problem_.task.minSuccess) return;
    for (RobotId r = 0; r < flows_.flows.size(); ++r)
      for (std::size_t k = 0; k < flows_.flows[r].size(); ++k) {
        std::vector<Flow>& all = flows_.flows[r][k];
        std::vector<int> renumbered(all.size(), -1);
        std::vector<Flow> kept;
        for (std::size_t f = 0; f < all.size(); ++f)
          if (reliable(all[f])) {
            renumbered[f] = static_cast<int>(kept.size());
            kept.push_back(std::move(all[f]));
          }
        all = std::move(kept);
        for (auto& chosen : startFlows_)
          if (int& c = chosen[r][k]; c >= 0) c = renumbered[static_cast<std::size_t>(c)];
      }
  }

  /// The start of the parameters (validated), reported at once.
  void offerGivenStart() {
    std::optional<TeamSolution> start = params_.start;
    if (!start && !params_.startFile.empty()) start = readStartSolution(problem_, params_.startFile);
    if (!start) return;
    if (const auto report = validate(problem_, *start); !report.valid())
      throw std::invalid_argument("the start solution is not valid: " + report.violations.front().message);
    offer(*start);
    starts_.push_back(std::move(*start));
  }

  /// Every flow, within its share of the time. Without time for a model of them, or with an
  /// incomplete set too large for CBC to search within a budget (B at 10 robots: a million
  /// columns), only the starts' flows are modelled.
  void enumerate() {
    const Termination stop = termination_.child(params_.enumerationShare);
    FlowLimits limits = params_.limits;
    limits.budgetBytes = budgetOf(termination_).bytes;
    flows_ = enumerateFlows(problem_, limits, &stop);
    if (!flows_.skipped.empty()) {
      skipped_.push_back("exact: the flow enumeration: " + flows_.skipped);
      for (auto& perRobot : flows_.flows)
        for (auto& perType : perRobot) perType.clear();
    }
    enumerationSeconds_ = termination_.elapsed();
    std::size_t flowNodes = 0;
    for (const auto& perRobot : flows_.flows)
      for (const auto& perType : perRobot)
        for (const Flow& f : perType) flowNodes += f.placed.size();
    if (termination_.shouldStop(0) || (!flows_.complete && flowNodes > kIncompleteModelNodes)) {
      for (auto& perRobot : flows_.flows)
        for (auto& perType : perRobot) perType.clear();
      flows_.complete = false;
    }
    dropUnreliable();
  }

  /// The charged bound on complete solutions (charged_bound.hpp): where the flows are not
  /// all enumerated the model bounds nothing, and where they are it comes before the model's.
  void chargedBound(double share) {
    if (termination_.shouldStop(0)) return;
    detail::ChargedBoundParams params;
    // After a complete enumeration the flows' bounds come next, and are stronger where they
    // prove (C and D): the quick rules only, without cycle rows or prices (D-25's proof took
    // 2.1 s with them, 1.5 s without).
    if (flows_.complete && !flows_.flows.empty()) {
      params.acyclicRules = 0;
      params.lagrangianIterations = 0;
    }
    // A known cost is the target of the bound's price steps: the incumbent's, or the source's
    // (asked only when there are steps: the source is asked once more after the enumeration).
    if (best_.has() && best_.figures().complete) params.upperBound = best_.figures().cost;
    if (source_ && params.lagrangianIterations > 0)
      if (const auto s = source_(); s && validate(problem_, *s).valid())
        if (const SolutionFigures f = computeFigures(problem_, *s); f.complete)
          params.upperBound = std::min(params.upperBound.value_or(f.cost), f.cost);
    const double started = termination_.elapsed();
    // A share of what is left, so that the flows' model still has time where it is complete
    // (and usually the stronger bound there: A at 10 robots, 40.76 against 40).
    const Termination stop = termination_.child(share);
    const detail::ChargedBound b = detail::chargedCostLowerBound(problem_, &stop, params);
    chargedSeconds_ = termination_.elapsed() - started;
    if (b.stoppedBy == StopReason::MemoryLimit) {
      chargedSkipped_ = "skipped: its candidates passed the memory budget";
      return;
    }
    if (std::isfinite(b.cost)) charged_ = b.cost;
    chargedRule_ = b.rule;
    chargedPriceGain_ = b.priceGain;
  }

  /// The model of the flows, unless the run stops first: then the model of no flow, which
  /// proves nothing (the flows count as incomplete) and which conclude() can still report on.
  void buildModel() {
    model_ = std::make_unique<const FlowModel>(problem_, flows_, &termination_);
    if (!model_->cut()) return;
    for (auto& perRobot : flows_.flows)
      for (auto& perType : perRobot) perType.clear();
    flows_.complete = false;
    startFlows_.clear();  // their indexes named the flows just dropped
    model_ = std::make_unique<const FlowModel>(problem_, flows_);
    modelCut_ = true;
  }

  /// The caller's incumbent joins the starts; every start's flows join the flow set.
  void collectStarts() {
    if (source_)
      if (auto s = source_(); s && validate(problem_, *s).valid()) {
        offer(*s);
        starts_.push_back(std::move(*s));
      }
    if (!termination_.shouldStop(0)) addStartFlows();  // columns for a model that will not be solved
  }

  void addStartFlows() {
    startFlows_ = addSolutionFlows(flows_, problem_, starts_);
    dropUnreliable();
  }

  /// A Lagrangian bound, the solutions its averaged choices round to, restricted models
  /// over the flows of least reduced cost, and the removal of the flows it proves useless.
  /// Only for complete flows and a complete incumbent: then the optimum serves every robot
  /// too, so the bound on complete solutions (the assigned columns fixed at 1) is a bound.
  void lagrangianPhase() {
    if (!flows_.complete || params_.lagrangianShare <= 0 || params_.lagrangianIterations == 0 ||
        !best_.figures().complete || termination_.shouldStop(0))
      return;
    ++step_;
    const bool outOfReach = model_->milp().nonzeros() > kLpOutOfReach;
    const Termination stop = termination_.child(
        outOfReach ? std::max(params_.lagrangianShare, kLagrangianShareOutOfReach) : params_.lagrangianShare);
    detail::LagrangianOptions options;
    options.convexityRows = model_->demandRows();
    options.fixedOne.assign(model_->milp().objective.size(), 0);
    for (int c : model_->assignedColumns()) options.fixedOne[static_cast<std::size_t>(c)] = 1;
    options.upperBound = objectiveOf(best_.figures());
    options.maxIterations = static_cast<int>(std::min<std::uint64_t>(params_.lagrangianIterations, 1u << 30));
    options.stop = &stop;
    options.initial = model_->fairShares();
    // Every cost is a multiple of the unit, so a bound above the incumbent's objective less
    // a unit proves it.
    if (unit_ > 0) options.stopAt = objectiveOf(best_.figures()) - unit_ + 1e-6 * unit_;
    const detail::LagrangianResult lag = detail::lagrangianBound(model_->milp(), options);
    lagrangianIterations_ = lag.iterations;
    if (!lag.found) return;
    const double complete = model_->weight() * static_cast<double>(n_);
    lagrangianCost_ = lag.bound + complete;
    lagrangian_ = detail::roundUpToUnit(*lagrangianCost_, unit_) - complete;
    const std::size_t startsBefore = starts_.size();
    offerRoundings(lag);
    solveRestricted(lag, outOfReach);
    // A smaller model is of use only to CBC, which needs time for it.
    if (!timeToLoad(model_->milp().nonzeros())) return;
    fixFlows(lag);
    if (flowsFixed_ > 0 || starts_.size() > startsBefore) {
      addStartFlows();
      buildModel();
    }
  }

  /// The averaged choices, rounded, may beat the incumbent (and sharpen the fixing).
  void offerRoundings(const detail::LagrangianResult& lag) {
    for (const auto mode : {detail::Rounding::MostTrusted, detail::Rounding::CheapestMargin})
      if (const auto cols =
              model_->columnsOf(detail::roundFlows(problem_, flows_, *model_, lag.primal, lag.penalty, mode))) {
        TeamSolution rounded = model_->extract(cols->first);
        if (validate(problem_, rounded).valid() && offer(rounded)) starts_.push_back(std::move(rounded));
      }
  }

  /// So may the MILP over the flows of least reduced cost (restricted_flows.hpp).
  void solveRestricted(const detail::LagrangianResult& lag, bool outOfReach) {
    const double incumbent = objectiveOf(best_.figures());
    if (params_.restrictedShare <= 0 || termination_.shouldStop(0) || *lagrangian_ >= incumbent - kObjectiveTolerance)
      return;
    ++step_;
    const Termination stop = termination_.child(outOfReach ? kRestrictedShareOutOfReach : params_.restrictedShare);
    restricted_ = detail::solveRestricted(problem_, flows_, *model_, lag.penalty, params_.restrictedFlows,
                                          best_.solution(), stop, [&](const TeamSolution& s) { return offer(s); });
    if (restricted_.improved) starts_.push_back(best_.solution());
  }

  /// A flow whose penalties (its own, its nodes', sensors', links'...) lift the bound above
  /// the incumbent is in no solution as good: it leaves the model.
  void fixFlows(const detail::LagrangianResult& lag) {
    const double incumbent = objectiveOf(best_.figures());
    const double limit = incumbent + relativeSlack(incumbent, kCutoffTolerance);
    for (RobotId r = 0; r < n_; ++r)
      for (std::size_t k = 0; k < flows_.flows[r].size(); ++k) {
        std::vector<Flow> kept;
        for (std::size_t f = 0; f < flows_.flows[r][k].size(); ++f) {
          double penalty = 0;
          for (int c : model_->forcedColumns(r, k, f)) penalty += lag.penalty[static_cast<std::size_t>(c)];
          if (lag.bound + penalty <= limit) kept.push_back(std::move(flows_.flows[r][k][f]));
        }
        flowsFixed_ += flows_.flows[r][k].size() - kept.size();
        flows_.flows[r][k] = std::move(kept);
      }
  }

  /// Stage 1, robots and cost: CBC, unless the Lagrangian bound already meets the
  /// incumbent (or comes within the gap asked for), or there is no time to load the model.
  void stageOne() {
    std::optional<double> cutoff;
    for (const auto& chosen : startFlows_)
      if (const auto cols = model_->columnsOf(chosen)) cutoff = std::min(cutoff.value_or(cols->second), cols->second);
    // The gap is relative to the cost; CBC's objective carries -w per robot, so it gets the
    // gap as an absolute one on a cost it cannot beat (the start's, or a lower bound).
    double referenceCost = best_.figures().complete ? best_.figures().cost : completeCostLowerBound(problem_);
    if (!std::isfinite(referenceCost)) referenceCost = 0;
    detail::MilpOptions options{secondsLeft(), std::max(params_.gap * referenceCost, latticeGap()), {}, &termination_};
    if (cutoff) options.cutoff = *cutoff - relativeSlack(*cutoff, kCutoffTolerance);
    ++step_;
    stageOne_.bound = -std::numeric_limits<double>::infinity();
    const double startObjective = objectiveOf(best_.figures());
    if (lagrangian_ && *lagrangian_ >= startObjective - relativeSlack(startObjective, kObjectiveTolerance)) {
      stageOne_.proven = true;  // the bound meets the incumbent: nothing is better
      stageOne_.bound = startObjective;
    } else if (lagrangian_ && params_.gap > 0 && *lagrangian_ >= startObjective - options.absoluteGap) {
      // within the gap asked for: CBC is not needed either
    } else if (!termination_.shouldStop(0) && timeToLoad(model_->milp().nonzeros())) {
      stageOne_ = solveMilp(model_->milp(), options);
    }
    if (lagrangian_) stageOne_.bound = std::max(stageOne_.bound, *lagrangian_);
    if (stageOne_.found()) offer(model_->extract(stageOne_.values));
    // A bound within the lattice gap of the incumbent proves it, also when CBC stopped
    // (its clock, or a root within its allowable gap of the cutoff) before it said so.
    if (params_.gap == 0 && best_.has() &&
        stageOne_.bound >= objectiveOf(best_.figures()) -
                               std::max(latticeGap(), relativeSlack(objectiveOf(best_.figures()), kObjectiveTolerance)))
      stageOne_.proven = true;
    proven_ = stageOne_.proven && flows_.complete;
  }

  /// How far below the incumbent's stage-1 objective a better solution must be: every cost
  /// is a multiple of the unit, and a robot more served is worth the weight, which exceeds
  /// every cost by at least 1. A bound closer than this proves the incumbent (0: no unit).
  [[nodiscard]] double latticeGap() const { return unit_ > 0 ? std::min(unit_, 1.0) * (1 - 1e-6) : 0.0; }

  /// Stage 2, success probability at the proven robots and cost.
  void stageTwo() {
    if (!proven_ || !best_.has() || termination_.shouldStop(0)) return;
    ++step_;
    const detail::MilpResult likely =
        solveMilp(model_->probabilityStage(best_.figures().assigned.size(), best_.figures().cost),
                  {secondsLeft(), 0, {}, &termination_});
    if (likely.found()) offer(model_->extract(likely.values));
    probabilityProven_ = likely.proven;
  }

  /// What is proven, the status and the statistics.
  SolveResult conclude() {
    const std::size_t assigned = best_.figures().assigned.size();
    SolutionBound bound;
    bound.assignedUpper = n_;
    if (flows_.complete) {
      const double incumbent = objectiveOf(best_.figures());
      const double objectiveBound = proven_ && params_.gap == 0 ? incumbent : std::min(stageOne_.bound, incumbent);
      bound = fromObjectiveBound(objectiveBound, model_->weight(), assigned, n_);
    }
    if (assigned == n_ && bound.assignedUpper == n_) {  // every robot served: the structural bound holds too
      bound.costLower = std::max(bound.costLower.value_or(0.0), completeCostLowerBound(problem_));
      if (charged_) bound.costLower = std::max(*bound.costLower, *charged_);
    }
    if (bound.costLower) bound.costLower = detail::roundUpToUnit(*bound.costLower, unit_);
    double gap = relativeGap(best_.figures(), bound).value_or(1.0);
    const bool optimal = proven_ && (assigned == 0 || probabilityProven_) && gap <= kObjectiveTolerance;
    if (optimal) gap = 0;

    best_.setIterations(step_);
    SolveResult result = best_.result(assigned == 0 && optimal ? SolveStatus::Infeasible : SolveStatus::Timeout,
                                      termination_.check(0).value_or(StopReason::Completed));
    if (optimal && assigned > 0) result.status = SolveStatus::Optimal;
    result.bound = bound;
    result.stats.skipped = skipped_;
    const auto& m = model_->milp();
    result.stats.extra = {{"proven_optimal", optimal},
                          // robots and cost proven; the success probability (the order's last key) may not be
                          {"cost_proven_optimal", proven_ && (params_.gap == 0 || gap <= kObjectiveTolerance)},
                          {"enumeration_complete", flows_.complete},
                          {"model_cut", modelCut_},
                          {"enumeration_s", enumerationSeconds_},
                          {"instances", flows_.instances.size()},
                          {"placed_nodes", flows_.placed.size()},
                          {"flows", model_->flowCount()},
                          {"columns", m.objective.size()},
                          {"rows", m.rows.size()},
                          {"nonzeros", m.nonzeros()},
                          {"starts", starts_.size()},
                          {"assigned_upper_bound", bound.assignedUpper},
                          {"cost_lower_bound", bound.costLower ? nlohmann::json(*bound.costLower) : nlohmann::json()},
                          {"gap", gap},
                          {"lagrangian_iterations", lagrangianIterations_},
                          {"flows_fixed", flowsFixed_},
                          {"restricted_models", restricted_.models},
                          {"restricted_flows_per_demand", restricted_.largestPerDemand}};
    if (lagrangianCost_) result.stats.extra["lagrangian_cost_bound"] = *lagrangianCost_;
    if (charged_) {
      result.stats.extra["charged_cost_bound"] = *charged_;
      result.stats.extra["charged_rule"] = chargedRule_;
      result.stats.extra["charged_price_gain"] = chargedPriceGain_;
      result.stats.extra["charged_bound_s"] = chargedSeconds_;
    }
    if (!chargedSkipped_.empty()) result.stats.extra["charged_cost_bound"] = chargedSkipped_;
    // The root LP's bound on the cost of serving every robot (what the relaxation gives).
    if (flows_.complete && std::isfinite(stageOne_.rootBound))
      result.stats.extra["root_lp_cost_bound"] = stageOne_.rootBound + model_->weight() * static_cast<double>(n_);
    return result;
  }

  const ExactParams& params_;
  const IncumbentSource& source_;
  const Problem& problem_;
  const Termination& termination_;
  Incumbent best_;
  const std::size_t n_;
  const double unit_;
  std::uint64_t step_ = 0;

  std::vector<std::string> skipped_;  // phases not started, each with why
  std::vector<TeamSolution> starts_;
  std::vector<std::vector<std::vector<int>>> startFlows_;
  FlowSet flows_;
  double enumerationSeconds_ = 0;
  std::optional<double> charged_;
  std::string chargedSkipped_;   // why the charged bound was given up, if it was
  int chargedRule_ = -1;         // the charge rule that gave it
  double chargedPriceGain_ = 0;  // what its MTH prices added
  double chargedSeconds_ = 0;
  std::unique_ptr<const FlowModel> model_;
  bool modelCut_ = false;  // the run stopped while the model was built

  std::optional<double> lagrangian_;      // on the stage-1 objective, rounded up to the cost unit
  std::optional<double> lagrangianCost_;  // the bound itself, on the cost of complete solutions
  int lagrangianIterations_ = 0;
  std::size_t flowsFixed_ = 0;
  detail::RestrictedRuns restricted_;

  detail::MilpResult stageOne_;
  bool proven_ = false;
  bool probabilityProven_ = false;
};

}  // namespace

std::string exactSummary(const SolveResult& r) {
  const auto& x = r.stats.extra;
  const std::string lower = r.bound && r.bound->costLower ? fmt::format("{:.10g}", *r.bound->costLower) : "unknown";
  return fmt::format(
      "{}; first solution {}, best at {:.3f} s, {:.3f} s in all; cost bound {}, gap {:.4g}%; {} flows ({} "
      "enumeration, {:.3f} s), model {} columns x {} rows",
      r.status == SolveStatus::Optimal ? "proven optimal" : "optimality not proven", firstSolutionText(r.stats),
      r.stats.bestSolutionSeconds, r.stats.elapsedSeconds, lower, 100 * x.value("gap", 1.0), x.value("flows", 0),
      x.value("enumeration_complete", false) ? "complete" : "incomplete", x.value("enumeration_s", 0.0),
      x.value("columns", 0), x.value("rows", 0));
}

std::string ExactSolver::summary(const SolveResult& result) const { return exactSummary(result); }

std::optional<std::string> ExactSolver::cannotFit(const Problem& problem, const ResourceBudget& budget) const {
  // The probe alone (flow_enumeration.hpp), on the enumeration's share of the time: without
  // all the flows the exact solver models only the starts' and proves nothing.
  FlowLimits limits = params_.limits;
  limits.probeOnly = true;
  limits.budgetBytes = budget.bytes;
  Termination clock;
  if (budget.seconds) clock.timeLimit(params_.enumerationShare * *budget.seconds);
  const FlowSet probe = enumerateFlows(problem, limits, &clock);
  if (probe.skipped.empty()) return std::nullopt;
  return "exact: the flow enumeration: " + probe.skipped;
}

SolveResult ExactSolver::solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) {
  return ExactRun(params_, incumbent_, problem, termination, progress).run();
}

}  // namespace sbcorla
