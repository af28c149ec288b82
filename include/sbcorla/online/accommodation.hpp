#pragma once
/// @file accommodation.hpp
/// @brief Accommodation (dissertation sections 3.4 and 6): valuation turns execution outcomes
/// into evidence, learning turns evidence into the success estimates the planner uses.
///
/// Evidence is counted per (schema, robot) and per (schema, robot type). The estimate of a
/// schema on a robot shrinks the robot's own record towards its type's, and the type's
/// towards the declared `success`, each with `priorStrength` pseudo-observations:
///   type  = (k * declared + s_type - s_robot) / (k + n_type - n_robot)
///   robot = (k * type + s_robot) / (k + n_robot)
/// so a robot of a type that fails is distrusted before it fails itself, and its own
/// record decides once it has one. Valuation schemas, when a team declares any, decide
/// whose outcomes count; learning schemas, when it declares any, decide which estimates
/// may change (see docs/online.md).
///
/// Forgetting: at each outcomes event (before its outcomes are counted) the evidence the
/// estimates use is multiplied by `forgetting`, so that old outcomes weigh less and an
/// estimate drifts back towards the prior: a robot pushed under a task's min_success by
/// early bad luck is planned again after a number of events that follows from the formula
/// (docs/online.md), and its new outcomes then decide. The counts kept (evidence(), the
/// repository) are what was observed; forgetting is how a session weighs them.
///
/// Optimism: a robot whose estimate fell under a task's min_success by bad luck is no longer
/// planned, so it would gather no evidence and stay out. The planner therefore uses
///   planned = min(declared, mean + optimism * sqrt(mean (1 - mean) / (k + n_robot + 1)))
/// when the posterior mean is under the declared success (the mean otherwise): an estimate
/// resting on few outcomes keeps the benefit of the doubt, one resting on many does not, and
/// nothing is believed better than declared without evidence that it is.
///
/// Chunks: each first-level chunk of a plan whose flow got an outcome for every node counts
/// one trial (a success iff every node succeeded), kept by chunk key for the repository,
/// where the chunk searches rank by it (chunks/chunk_record.hpp).

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/store_types.hpp"
#include "sbcorla/model/success_estimates.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief Parameters of accommodation.
struct AccommodationParams {
  bool enabled = true;        ///< false: outcomes are counted but plans use the declared success
  double priorStrength = 10;  ///< pseudo-observations of the declared success (> 0)
  double forgetting = 1;      ///< weight kept by old evidence at each outcomes event, in (0, 1]; 1: none
  /// Benefit of the doubt, in standard deviations (>= 0; 0: plan with the posterior mean):
  /// an estimate under the declared success is planned as min(declared, mean + optimism * sd).
  double optimism = 1;
  /// @brief Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// @brief The parameter table of accommodation (`sbcorla params`, the online command's flags).
const ParamTable<AccommodationParams>& accommodationParamTable();

/// @brief Trials and successes.
struct Evidence {
  std::uint64_t trials = 0, successes = 0;
};

/// @brief The evidence gathered and the estimates it gives.
class Accommodation {
 public:
  explicit Accommodation(AccommodationParams params = {});

  /// @brief Valuation: records one outcome of an instance of `schema` on robot `robot` of
  /// `problem`. Returns false (and records nothing) when the team's valuation schemas do
  /// not evaluate it.
  bool record(const Problem& problem, RobotId robot, SchemaId schema, bool succeeded);
  /// @brief Learning: the estimates for every (robot, schema) of `problem` with evidence
  /// (empty when accommodation is disabled).
  [[nodiscard]] SuccessEstimates estimates(const Problem& problem) const;
  /// @brief The estimate of `schema` on `robot` the planner uses: the posterior mean with the
  /// benefit of the doubt (`optimism`); declared when there is no evidence.
  [[nodiscard]] double estimate(const Problem& problem, RobotId robot, SchemaId schema) const;
  /// @brief The posterior mean of `schema` on `robot` (declared when there is no evidence).
  [[nodiscard]] double posteriorMean(const Problem& problem, RobotId robot, SchemaId schema) const;

  /// @brief Evidence by (schema name, robot type, robot id); an empty robot id holds a
  /// type's evidence from robots no longer known (loaded, or left).
  using Key = std::tuple<std::string, std::string, std::string>;
  [[nodiscard]] const std::map<Key, Evidence>& evidence() const { return byRobot_; }
  /// @brief Adds evidence (loading a store, merging another session's); not "new".
  void add(const Key& key, Evidence e);
  /// @brief One outcomes event begins: the evidence the estimates use is multiplied by
  /// `forgetting` (nothing changes with the default 1).
  void forget();
  /// @brief The weight of the evidence of a (schema, type, robot) key as the estimates use it:
  /// (trials, successes) after forgetting.
  [[nodiscard]] std::pair<double, double> weighted(const Key& key) const;

  /// @brief Valuation of a chunk: one execution of `chunk`, a success iff every node succeeded.
  void recordChunk(const FirstLevelChunk& chunk, bool succeeded);
  /// @brief Chunk evidence by chunk key, gathered in this session.
  [[nodiscard]] const std::map<std::string, Evidence>& chunkEvidence() const { return byChunk_; }
  /// @brief The chunk evidence recorded since the last call (what a repository has not seen yet).
  std::vector<ChunkOutcomes> takeNewChunks();
  /// @brief The evidence recorded since the last call (what a store has not seen yet).
  std::map<Key, Evidence> takeNew() { return std::exchange(new_, {}); }
  [[nodiscard]] const AccommodationParams& params() const { return params_; }
  [[nodiscard]] nlohmann::json toJson() const;

 private:
  [[nodiscard]] bool mayLearn(const Problem& problem, SchemaId schema) const;
  struct Posterior {
    double mean;    ///< shrunk towards the type's, the type's towards the declared success
    double weight;  ///< k + the robot's own (weighted) trials
  };
  [[nodiscard]] Posterior posterior(const Problem& problem, RobotId robot, SchemaId schema) const;
  AccommodationParams params_;
  std::map<Key, Evidence> byRobot_;
  std::map<Key, Evidence> new_;
  struct Weight {
    double trials = 0, successes = 0;
  };
  std::map<Key, Weight> weightByRobot_;                           ///< byRobot_ after forgetting
  std::map<std::pair<std::string, std::string>, Weight> byType_;  ///< (schema, type), after forgetting
  std::map<std::string, Evidence> byChunk_;
  std::map<std::string, ChunkOutcomes> newChunks_;
};

}  // namespace sbcorla
