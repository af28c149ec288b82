#pragma once
/// @file online_session.hpp
/// @brief A team that changes while it works (issue "online"): the session holds the team,
/// the task, what accommodation learned and the current plan. Each event that changes the
/// team, the task or the estimates gets a repaired plan at once (keep what is still valid,
/// serve the robots that lost their flows); improve() then runs a portfolio warm-started
/// from it and publishes each better plan. Every plan carries its version, the event it
/// answers and what changed from the one before.

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/online/accommodation.hpp"
#include "sbcorla/online/online_event.hpp"
#include "sbcorla/online/plan_change.hpp"
#include "sbcorla/online/plan_repair.hpp"
#include "sbcorla/online/team_state.hpp"
#include "sbcorla/search/termination.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief Parameters of a session.
struct OnlineParams {
  double repairSeconds = 1.0;          ///< time limit of a repair's fill (> 0)
  std::string improveAlgo = "hybrid";  ///< what improve() runs (a registered --algo)
  nlohmann::json improveParams = nlohmann::json::object();
  std::shared_ptr<LearnedStore> store;  ///< the learned store the chunk searches read (null: none)
  bool fewestChanges = true;            ///< among plans of the same rank, fewer robots changed first
  double changeWeight = 0;              ///< cost units one changed robot weighs against cost (>= 0)
  /// Keep the potential solutions across repairs (they change only with the task): the
  /// same plans, sooner. Off only to check that.
  bool cachePotentials = true;
  AccommodationParams accommodation;
  /// @brief Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// @brief The parameter table of a session (with accommodation's embedded): `sbcorla params`,
/// the online command's flags. `improveParams` is the improving solver's, read by its table.
const ParamTable<OnlineParams>& onlineParamTable();

/// @brief The flow of one goal edge of a plan, as outcomes find it: its nodes (index, robot
/// id, schema name) and its first-level chunk.
struct PlanFlow {
  struct Node {
    std::uint32_t index = 0;
    std::string robot, schema;
  };
  std::vector<Node> nodes;
  FirstLevelChunk chunk;
};

/// @brief One published plan.
struct PlanVersion {
  std::uint64_t version = 0;
  std::string cause;   ///< the event it answers ("start", "leave r3", ...)
  std::string source;  ///< "repair", or "improve:<member>"
  TeamSolution solution;
  SolutionFigures figures;
  PlanChange change;            ///< from the previous version
  double latencySeconds = 0;    ///< from the event to this plan
  std::size_t robotsKept = 0;   ///< robots the repair kept served as they were
  std::vector<PlanFlow> flows;  ///< one per goal edge, for the chunks' evidence
};

/// @brief An online planning session.
class OnlineSession {
 public:
  /// @brief Plans for `initial` at once (version 1, cause "start").
  explicit OnlineSession(const Problem& initial, OnlineParams params = {});

  /// @brief Applies an event and returns the plan that answers it: a new version when the
  /// team, the task or the judged figures changed, else the current one. Throws
  /// std::invalid_argument for an event that does not fit (unknown robot, sensor, node...),
  /// leaving the session unchanged.
  const PlanVersion& apply(const OnlineEvent& event);
  /// @brief Runs the improvement search warm-started from the current plan until
  /// `termination` stops it; publishes (and makes current) each plan that comes first in
  /// the session's order. Returns the number of plans published.
  std::size_t improve(const Termination& termination, const std::function<void(const PlanVersion&)>& publish = {});

  [[nodiscard]] const PlanVersion& plan() const { return history_.back(); }
  /// @brief The problem as planned now: team, task and the estimates of accommodation.
  [[nodiscard]] const Problem& problem() const { return problem_; }
  [[nodiscard]] const TeamState& state() const { return state_; }
  [[nodiscard]] const Accommodation& accommodation() const { return accommodation_; }
  [[nodiscard]] Accommodation& accommodation() { return accommodation_; }
  /// @brief Rebuilds the estimates from the evidence (after loading some) and re-judges the plan.
  const PlanVersion& refreshEstimates(const std::string& cause);
  /// @brief What the session plans with, computed from the problem each time it changes.
  using Belief = std::function<SuccessEstimates(const Problem&)>;
  /// @brief Plans with `belief` in place of accommodation's estimates from now on (outcomes
  /// are still recorded as evidence); an empty function goes back to accommodation. The
  /// plan is re-judged at once and repaired when the robots it serves change (an oracle
  /// that knows the true success probabilities is a session with such a belief).
  const PlanVersion& setBelief(Belief belief, const std::string& cause = "belief");
  /// @brief Whether plan `a` comes before `b` in the session's order: more robots served,
  /// then cost (plus changeWeight per robot changed), then fewer robots changed (with
  /// fewestChanges), then success probability.
  [[nodiscard]] bool precedes(const SolutionFigures& a, std::size_t changedA, const SolutionFigures& b,
                              std::size_t changedB) const;

 private:
  const PlanVersion& replan(Problem next, const std::string& cause, Termination::Clock::time_point started);
  [[nodiscard]] PlanVersion repaired(const Problem& next, const std::string& cause,
                                     Termination::Clock::time_point started);
  void publish(PlanVersion v);
  void recordOutcomes(const OnlineEvent& event);
  [[nodiscard]] SuccessEstimates believed(const Problem& problem) const;

  OnlineParams params_;
  TeamState state_;
  Accommodation accommodation_;
  Belief belief_;
  Problem problem_;
  std::deque<PlanVersion> history_;  ///< the last few versions (outcomes may name them)
  std::uint64_t versions_ = 0;
  PotentialCache potentials_;  ///< with params_.cachePotentials
};

}  // namespace sbcorla
