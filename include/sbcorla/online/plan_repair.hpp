#pragma once
/// @file plan_repair.hpp
/// @brief Repair after a change of the team or the task: keep every part of the current plan
/// that is still valid, then serve the robots that lost their flows, reusing what was kept.

#include <memory>
#include <string>
#include <vector>

#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"
#include "sbcorla/search/potential_solution.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla {

/// @brief What survives of a plan in a changed problem.
struct KeptPlan {
  TeamSolution solution;          ///< valid in the new problem
  std::vector<RobotId> served;    ///< robots (new ids) still served exactly as before
  std::vector<RobotId> unserved;  ///< robots (new ids) the kept part does not serve
};

/// @brief Carries `plan` (valid for `before`) into `after`, whose robots are matched to
/// `before`'s by id: instances on robots that left, about robots that left, or whose
/// schema the robot lost are dropped, then every instance no longer fed, and the goal
/// edges of every robot no longer fully served (or whose closure falls under the task's
/// min_success); what no goal needs any more goes too. The result is valid in `after`.
KeptPlan keepValidPart(const Problem& before, const TeamSolution& plan, const Problem& after);

/// @brief The potential solutions of a session's problems, listed once per task: they
/// depend on the catalog (fixed in a session) and the task's required types, not on the
/// robots, so a repair after a robot joined, left or lost a sensor reuses them.
class PotentialCache {
 public:
  /// @brief The potential solutions of `problem` (whose catalog must be the one of every
  /// problem asked before), listed when its required types differ from the last ones.
  std::shared_ptr<const std::vector<PotentialSolution>> get(const Problem& problem);

 private:
  std::vector<TypeId> required_;
  std::shared_ptr<const std::vector<PotentialSolution>> listed_;
};

/// @brief The kept part with the unserved robots served by one CA ordering over them
/// (fewest options first), reusing the kept instances; `termination` bounds it. With
/// `cache`, the potential solutions come from it (the same plan, sooner).
TeamSolution repairPlan(const Problem& after, const KeptPlan& kept, const Termination& termination,
                        PotentialCache* cache = nullptr);

}  // namespace sbcorla
