#include "sbcorla/online/online_session.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>

#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/online/plan_repair.hpp"
#include "sbcorla/portfolio/registry.hpp"

namespace sbcorla {
namespace {

constexpr std::size_t kHistory = 16;  // plan versions outcomes may still name

double secondsSince(Termination::Clock::time_point t) {
  return std::chrono::duration<double>(Termination::Clock::now() - t).count();
}

}  // namespace

const ParamTable<OnlineParams>& onlineParamTable() {
  static const ParamTable<OnlineParams> table = [] {
    ParamTable<OnlineParams> t("online");
    t.add("repair_seconds", SBCORLA_FIELD(repairSeconds), above(0.0), "time limit of one repair", "repair time limit")
        .flag("--repair-seconds", FlagKind::Value, "Time limit of one repair");
    t.addText("improve_algo", SBCORLA_FIELD(improveAlgo), "what improves each repaired plan (a registered algorithm)");
    t.add("change_weight", SBCORLA_FIELD(changeWeight), atLeast(0.0),
          "cost units one changed robot weighs against cost", "change weight")
        .flag("--change-weight", FlagKind::Value, "Cost units one changed robot weighs against cost");
    t.addFlag("fewest_changes", SBCORLA_FIELD(fewestChanges),
              "among plans of the same rank, prefer the one that changes fewer robots")
        .flag("--any-changes", FlagKind::SetsFalse,
              "Do not prefer, among plans of the same rank, the one that changes fewer robots");
    t.addFlag("cache_potentials", SBCORLA_FIELD(cachePotentials),
              "keep the potential solutions across repairs (the same plans, sooner)");
    t.embed(accommodationParamTable(), SBCORLA_FIELD(accommodation));
    t.rule([](const OnlineParams& p) {
      if (!findSolver(p.improveAlgo))
        throw std::invalid_argument("unknown improvement algorithm '" + p.improveAlgo +
                                    "' (available: " + solverNames() + ")");
    });
    return t;
  }();
  return table;
}

void OnlineParams::validate() const { onlineParamTable().check(*this); }

OnlineSession::OnlineSession(const Problem& initial, OnlineParams params)
    : params_(std::move(params)), state_(initial), accommodation_(params_.accommodation) {
  params_.validate();
  const auto started = Termination::Clock::now();
  problem_ = state_.problem();
  Termination t;
  t.timeLimit(params_.repairSeconds);
  const KeptPlan empty = keepValidPart(problem_, {}, problem_);
  PlanVersion v;
  v.cause = "start";
  v.source = "repair";
  v.solution = repairPlan(problem_, empty, t, params_.cachePotentials ? &potentials_ : nullptr);
  v.figures = computeFigures(problem_, v.solution);
  v.change = planChange(problem_, {}, problem_, v.solution);
  v.latencySeconds = secondsSince(started);
  publish(std::move(v));
}

void OnlineSession::publish(PlanVersion v) {
  v.version = ++versions_;
  // The flows as outcomes will name them, with the team the plan was made for.
  try {
    for (GoalChunk& g : goalChunks(problem_, v.solution)) {
      PlanFlow flow;
      for (std::uint32_t n : g.nodes)
        flow.nodes.push_back({n, problem_.team.robot(v.solution.nodes[n].robot).id,
                              problem_.team.schema(v.solution.nodes[n].schema).name});
      flow.chunk = std::move(g.chunk);
      v.flows.push_back(std::move(flow));
    }
  } catch (const std::invalid_argument&) {
    v.flows.clear();  // not valid (cannot happen for a published plan): no chunk to learn about
  }
  history_.push_back(std::move(v));
  if (history_.size() > kHistory) history_.pop_front();
}

bool OnlineSession::precedes(const SolutionFigures& a, std::size_t changedA, const SolutionFigures& b,
                             std::size_t changedB) const {
  if (a.assigned.size() != b.assigned.size()) return a.assigned.size() > b.assigned.size();
  const double ca = a.cost + params_.changeWeight * static_cast<double>(changedA);
  const double cb = b.cost + params_.changeWeight * static_cast<double>(changedB);
  if (!nearlyEqual(ca, cb)) return ca < cb;
  if (params_.fewestChanges && changedA != changedB) return changedA < changedB;
  if (!nearlyEqual(a.successProbability, b.successProbability)) return a.successProbability > b.successProbability;
  return false;
}

const PlanVersion& OnlineSession::replan(Problem next, const std::string& cause,
                                         Termination::Clock::time_point started) {
  next.estimates = believed(next);
  PlanVersion v = repaired(next, cause, started);
  problem_ = std::move(next);
  publish(std::move(v));
  return plan();
}

PlanVersion OnlineSession::repaired(const Problem& next, const std::string& cause,
                                    Termination::Clock::time_point started) {
  const PlanVersion& current = plan();
  const KeptPlan kept = keepValidPart(problem_, current.solution, next);
  Termination t;
  t.timeLimit(params_.repairSeconds);
  PlanVersion v;
  v.cause = cause;
  v.source = "repair";
  v.solution = repairPlan(next, kept, t, params_.cachePotentials ? &potentials_ : nullptr);
  v.figures = computeFigures(next, v.solution);
  v.change = planChange(problem_, current.solution, next, v.solution);
  v.robotsKept = kept.served.size();
  v.latencySeconds = secondsSince(started);
  return v;
}

void OnlineSession::recordOutcomes(const OnlineEvent& event) {
  const PlanVersion* source = &plan();
  if (event.plan) {
    source = nullptr;
    for (const auto& v : history_)
      if (v.version == *event.plan) source = &v;
    if (!source)
      throw std::invalid_argument(
          fmt::format("outcomes: plan version {} is not known (the last {} are kept)", *event.plan, kHistory));
  }
  // Resolve everything first: a bad outcome leaves the evidence unchanged. Nodes of an
  // older plan are named by robot id and schema, which outlive the team they were planned for.
  struct Resolved {
    std::string robot, schema;
    bool ok;
    std::optional<std::uint32_t> node;
    bool counted = false;
  };
  std::vector<Resolved> resolved;
  for (const auto& o : event.outcomes) {
    if (o.node) {
      if (*o.node >= source->solution.nodes.size())
        throw std::invalid_argument(fmt::format("outcomes: plan {} has no node n{}", source->version, *o.node));
      const SchemaInstance& n = source->solution.nodes[*o.node];
      const Team* team = &problem_.team;
      if (n.robot >= team->robotCount()) throw std::invalid_argument("outcomes: the node's robot is not known");
      resolved.push_back({team->robot(n.robot).id, team->schema(n.schema).name, o.succeeded, *o.node});
    } else {
      resolved.push_back({o.robot, o.schema, o.succeeded, std::nullopt});
    }
  }
  for (const auto& r : resolved) {
    const auto robot = problem_.team.findRobot(r.robot);
    const auto schema = problem_.team.findSchema(r.schema);
    if (!schema) throw std::invalid_argument("outcomes: unknown schema '" + r.schema + "'");
    if (!robot) continue;  // a robot that left since: its outcome no longer teaches anything here
    if (!problem_.team.hasSchema(*robot, *schema))
      throw std::invalid_argument("outcomes: robot '" + r.robot + "' cannot run schema '" + r.schema + "'");
  }
  accommodation_.forget();
  for (auto& r : resolved) {
    const auto robot = problem_.team.findRobot(r.robot);
    if (robot) r.counted = accommodation_.record(problem_, *robot, *problem_.team.findSchema(r.schema), r.ok);
  }
  // A flow every node of which got a counted outcome is one trial of its chunk; a success
  // iff all of them succeeded. An outcome names a node by index, or every node of its robot
  // and schema. Whether all of a node's outcomes succeeded, by index and by name:
  std::unordered_map<std::uint32_t, bool> byNode;
  std::map<std::pair<std::string_view, std::string_view>, bool> byName;
  for (const auto& r : resolved) {
    if (!r.counted) continue;
    if (r.node) {
      auto [it, added] = byNode.try_emplace(*r.node, r.ok);
      it->second = it->second && r.ok;
    } else {
      auto [it, added] = byName.try_emplace({r.robot, r.schema}, r.ok);
      it->second = it->second && r.ok;
    }
  }
  for (const PlanFlow& flow : source->flows) {
    bool all = !flow.nodes.empty(), ok = true;
    for (const PlanFlow::Node& n : flow.nodes) {
      const auto i = byNode.find(n.index);
      const auto j = byName.find({n.robot, n.schema});
      if (i == byNode.end() && j == byName.end()) {
        all = false;
        break;
      }
      ok = ok && (i == byNode.end() || i->second) && (j == byName.end() || j->second);
    }
    if (all) accommodation_.recordChunk(flow.chunk, ok);
  }
}

SuccessEstimates OnlineSession::believed(const Problem& problem) const {
  return belief_ ? belief_(problem) : accommodation_.estimates(problem);
}

const PlanVersion& OnlineSession::setBelief(Belief belief, const std::string& cause) {
  belief_ = std::move(belief);
  return refreshEstimates(cause);
}

const PlanVersion& OnlineSession::refreshEstimates(const std::string& cause) {
  const auto started = Termination::Clock::now();
  Problem next = problem_;
  next.estimates = believed(next);
  const SolutionFigures judged = computeFigures(next, plan().solution);
  const bool sameServed = judged.assigned == plan().figures.assigned;
  if (sameServed && !judged.complete && !next.team.robots().empty()) {
    // Robots left out may deserve trust again (forgetting, or their type's successes): a
    // repair that serves more of them is published.
    PlanVersion v = repaired(next, cause, started);
    if (v.figures.assigned.size() > judged.assigned.size()) {
      problem_ = std::move(next);
      publish(std::move(v));
      return plan();
    }
  }
  if (sameServed) {
    problem_ = std::move(next);
    history_.back().figures = judged;  // the same plan, judged with what is believed now
    return plan();
  }
  return replan(std::move(next), cause, started);
}

const PlanVersion& OnlineSession::apply(const OnlineEvent& event) {
  const auto started = Termination::Clock::now();
  switch (event.kind) {
    case OnlineEvent::Kind::Join: state_.addRobot(event.robot); break;
    case OnlineEvent::Kind::Leave: state_.removeRobot(event.robotId); break;
    case OnlineEvent::Kind::SensorFailed: state_.failSensor(event.robotId, event.sensor); break;
    case OnlineEvent::Kind::SensorRepaired: state_.repairSensor(event.robotId, event.sensor); break;
    case OnlineEvent::Kind::Task: state_.setTask(event.required, event.minSuccess); break;
    case OnlineEvent::Kind::Outcomes: recordOutcomes(event); return refreshEstimates(describe(event));
  }
  return replan(state_.problem(), describe(event), started);
}

std::size_t OnlineSession::improve(const Termination& termination,
                                   const std::function<void(const PlanVersion&)>& publishFn) {
  nlohmann::json p = params_.improveParams;
  const SolverEntry* entry = findSolver(params_.improveAlgo);
  if (entry->store == StoreUse::Requires && !params_.store) return 0;
  // The chunk searches weigh chunk records with accommodation's prior strength.
  if (entry->accepts("prior_strength") && !p.contains("prior_strength"))
    p["prior_strength"] = params_.accommodation.priorStrength;
  SolverContext context;
  if (entry->store != StoreUse::None) context.store = params_.store;
  auto solver = entry->make(p, context);
  const Problem problem = problem_;
  const TeamSolution start = plan().solution;
  const PlanVersion base = plan();
  solver->setIncumbentSource([start] { return std::optional<TeamSolution>(start); });

  std::mutex mutex;
  std::size_t published = 0;
  const auto consider = [&](const TeamSolution& s, std::string_view from) {
    const std::lock_guard lock(mutex);
    if (!validate(problem, s).valid()) return;
    const SolutionFigures f = computeFigures(problem, s);
    const PlanChange change = planChange(problem, base.solution, problem, s);
    const PlanVersion& now = plan();
    const std::size_t nowChanged = now.version == base.version ? 0 : now.change.robotsChanged.size();
    if (!precedes(f, change.robotsChanged.size(), now.figures, nowChanged)) return;
    PlanVersion v;
    v.cause = base.cause;
    v.source = "improve:" + std::string(from.empty() ? solver->name() : from);
    v.solution = s;
    v.figures = f;
    v.change = planChange(problem, now.solution, problem, s);
    v.latencySeconds = termination.elapsed();
    publish(std::move(v));
    ++published;
    if (publishFn) publishFn(plan());
  };
  SolveResult r = solver->solve(problem, termination, [&](const ProgressEvent& e) {
    if (e.improved && e.solution && e.source != "start") consider(*e.solution, e.source);
  });
  consider(r.solution, r.stats.bestFrom.empty() ? std::string(solver->name()) : r.stats.bestFrom);
  return published;
}

}  // namespace sbcorla
