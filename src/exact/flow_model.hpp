#pragma once
// The MILP over a FlowSet (see exact_solver.hpp for the formulation) and the way back from
// its solutions to team solutions and from team solutions to its columns.

#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <vector>

#include "milp.hpp"
#include "sbcorla/exact/flow_enumeration.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla::detail {

class FlowModel {
 public:
  /// `stop`, when given, is polled between robots: once it stops, the model is left
  /// unfinished and cut() says so (a large flow set takes seconds to model).
  FlowModel(const Problem& problem, const FlowSet& flows, const Termination* stop = nullptr);
  /// Whether the stop left this model unfinished: it must not be solved.
  [[nodiscard]] bool cut() const { return cut_; }

  /// Stage 1: cost - weight * assigned, with `weight` above every possible cost.
  [[nodiscard]] const Milp& milp() const { return milp_; }
  [[nodiscard]] double weight() const { return weight_; }
  [[nodiscard]] std::size_t flowCount() const { return flowCount_; }
  /// The rows `at most one flow` of each demand, and the columns `robot r is assigned`.
  [[nodiscard]] const std::vector<int>& demandRows() const { return demandRows_; }
  [[nodiscard]] const std::vector<int>& assignedColumns() const { return assignedCol_; }
  /// Multipliers for a Lagrangian bound that split each placed node's and sensor's cost
  /// equally over the demands whose flows use it, and price each demand's cover row at
  /// its cheapest flow under that split (a bound by itself: fair shares).
  [[nodiscard]] std::vector<double> fairShares() const;
  /// The columns a solution with flow f of (r, k) has at 1: the flow's, its placed nodes',
  /// sensors', links', sub-team members' and helper columns.
  [[nodiscard]] std::vector<int> forcedColumns(RobotId r, std::size_t k, std::size_t f) const;
  /// The column of flow f of robot r's required type k.
  [[nodiscard]] int flowColumn(RobotId r, std::size_t k, std::size_t f) const { return flowCol_[r][k][f]; }

  /// Stage 2: the same rows, at least `assigned` robots and cost at most `cost`,
  /// maximising the sum of log-successes (as a minimisation of -log).
  [[nodiscard]] Milp probabilityStage(std::size_t assigned, double cost) const;

  /// The team solution of a column vector (the union of its chosen flows).
  [[nodiscard]] TeamSolution extract(const std::vector<double>& values) const;

  /// The column vector choosing flow `chosen[r][k]` (-1: none) for each demand, and the
  /// stage-1 objective of that choice; nullopt when it breaks a row (e.g. MTH).
  [[nodiscard]] std::optional<std::pair<std::vector<double>, double>> columnsOf(
      const std::vector<std::vector<int>>& chosen) const;

 private:
  int placedColumn(std::uint32_t placed);
  /// (sender, sensor of the sender that the flow uses, receiver) of each link of a flow.
  [[nodiscard]] std::set<std::tuple<RobotId, SensorId, RobotId>> helperKeys(const Flow& f) const;
  int sensorColumn(RobotId robot, SensorId sensor);
  /// The bound on a robot's sum of -log(estimate) over its closure, when the model needs
  /// that row (min_success with two or more required types).
  static std::optional<double> closureLogFloor(const Problem& problem);
  [[nodiscard]] double minusLogEstimate(std::uint32_t placed) const;

  const Problem& problem_;
  const FlowSet& fs_;
  Milp milp_;
  double weight_ = 1;
  bool cut_ = false;
  std::size_t flowCount_ = 0;
  std::vector<std::vector<std::vector<int>>> flowCol_;  // [r][k][flow]
  std::vector<int> assignedCol_;
  std::vector<int> demandRows_, coverRows_;
  std::vector<std::pair<int, int>> payerRows_;  // (row, the column paying for it): per-demand linking
  std::map<std::uint32_t, int> placedCol_;
  std::map<std::pair<RobotId, SensorId>, int> sensorCol_;
  std::map<std::pair<RobotId, RobotId>, int> mssCol_, mthCol_;
  std::map<std::tuple<RobotId, SensorId, RobotId>, int> helperCol_;  // (sender, its sensor, receiver)
  std::map<std::pair<RobotId, std::uint32_t>, int> closureCol_;      // (robot, placed): in its closure
};

}  // namespace sbcorla::detail
