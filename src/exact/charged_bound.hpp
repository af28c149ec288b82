#pragma once
// A lower bound on the cost of every solution that serves every robot, without the flows
// (for teams whose flows are too many to enumerate: application B from 10 robots, every
// application from 100 robots).
//
// Each instance is charged to one robot (a ChargeRule, charged_robot_model.hpp); each
// sensor to its owner. In a solution, robot j's goal needs a derivation (the instances
// upstream of its goal edges, acyclic); what of it is charged to j, with j's sensors it
// uses, is at least the cheapest such derivation, where instances charged to others cost
// nothing. Charges are disjoint, so these minima add up to a bound; every rule gives one,
// and the best is kept. The minimum is relaxed (MSS and MTH dropped) and found by CBC, one
// small model per robot, or per orbit of identical robots on a team of a few robots
// (team_orbits.hpp), which is what makes it fast at 1,000 robots.
//
// MTH comes back as a Lagrangian term: with a price lambda >= 0 per robot, a robot pays
// the price of every robot with a link into it, and the bound is the sum of these minima
// less MTH times the sum of the prices (each robot has at most MTH receivers, so the
// prices paid are at most that). Prices are equal within an orbit; a subgradient method
// raises them where the minima ask for more links than the senders can give (application
// D, where help is short).

#include <cstdint>
#include <optional>
#include <vector>

#include "charged_robot_model.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla::detail {

struct ChargedBoundParams {
  bool orbits = true;   ///< one model per orbit of identical robots, on its reduced team
  bool acyclic = true;  ///< forbid derivations that support themselves (rows added as needed)
  /// The rules tried; the bound is the best of them.
  std::vector<ChargeRule> rules{{true, false}, {false, true}, {false, false}, {true, true}};
  /// The rules (best first without cycle rows) that are computed again with them.
  int acyclicRules = 1;
  int lagrangianIterations = 30;     ///< subgradient steps on the MTH prices at most (0: no prices)
  std::optional<double> upperBound;  ///< the cost of a known complete solution: the steps' target
  /// @brief Throws std::invalid_argument naming the parameter that is out of range.
  void validate() const;
};

struct ChargedBound {
  double cost = 0;               ///< a bound on complete solutions (+inf: some robot cannot be served)
  std::vector<double> perRobot;  ///< each robot's share of it (they add up to `cost`)
  bool complete = true;          ///< false when `stop` fired before every robot's model
  /// Why the candidates were not all listed (the bound is then 0): cancelled or time, or
  /// memory pressure (the structure gave up before the search had to stop).
  std::optional<StopReason> stoppedBy;
  int rule = -1;                 ///< the index of the rule that gave it
  double priceGain = 0;          ///< what the MTH prices added to that rule's bound
  int lagrangianIterations = 0;  ///< subgradient steps taken
  std::size_t models = 0;        ///< robot models solved
};

/// @brief The charged bound; valid when stopped at any point (a weaker one then).
ChargedBound chargedCostLowerBound(const Problem& problem, const Termination* stop = nullptr,
                                   const ChargedBoundParams& params = {});

}  // namespace sbcorla::detail
