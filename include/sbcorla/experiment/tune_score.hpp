#pragma once
/// @file tune_score.hpp
/// @brief How `sbcorla tune` scores and compares EL's settings: each run's outcome read back
/// from the CSV, candidates ranked team by team (paired: every candidate of a round runs on
/// the same teams), and how much each searched parameter mattered.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/experiment/csv_log.hpp"
#include "sbcorla/experiment/tune_spec.hpp"

namespace sbcorla {

/// @brief One run's outcome: what EL's solution left undone and what it cost.
struct RunOutcome {
  std::size_t unserved = 0;  ///< robots not served (every robot: an error or an invalid solution)
  double cost = 0;           ///< the validator's cost (+inf for an error or an invalid solution)
  double seconds = 0;        ///< EL's elapsed time
  bool complete = false;     ///< every robot served
};

/// @brief Whether `a` ranks above `b`: fewer robots unserved, then a lower cost (an
/// incomplete solution always ranks below a complete one, whatever it costs). Time does not
/// rank: it is reported beside.
bool betterOutcome(const RunOutcome& a, const RunOutcome& b);

/// @brief The outcomes of a study's CSV rows (recordColumns()), by run key; a key written
/// twice keeps its first row.
std::map<std::string, RunOutcome> outcomesByKey(const CsvTable& table);

/// @brief A candidate's figures over a set of teams.
struct CandidateScore {
  int candidate = 0;
  double meanRank = 0;      ///< rank among the round's candidates on each team (1 best, ties shared), averaged
  double meanUnserved = 0;  ///< robots unserved per team
  double meanCost = 0;      ///< over the teams it served completely (0 when none)
  double meanSeconds = 0;
  std::size_t teams = 0, complete = 0;
};

/// @brief Ranks candidates on the same teams: `outcomes[i][t]` is candidate `ids[i]` on team
/// t. Returns the scores in the order of `ids`.
std::vector<CandidateScore> rankCandidates(const std::vector<int>& ids,
                                           const std::vector<std::vector<RunOutcome>>& outcomes);
/// @brief Whether `a` is the better score: lower mean rank, then fewer robots unserved, then
/// the lower candidate id (the defaults win a tie: no change without evidence).
bool betterScore(const CandidateScore& a, const CandidateScore& b);

/// @brief Tuned settings against the defaults, paired team by team (the test teams, or the
/// training teams of the last round).
struct TuneComparison {
  std::size_t teams = 0;         ///< teams (sizes × seeds)
  std::size_t bothComplete = 0;  ///< teams both settings served completely (the cost ratio's)
  /// @brief Mean over those teams of tuned cost / default cost (below 1: the tuned settings
  /// found cheaper solutions); nullopt when there is no such team.
  std::optional<double> costRatio;
  double defaultCost = 0, tunedCost = 0;      ///< mean cost over the same teams
  double defaultServed = 0, tunedServed = 0;  ///< share of the robots served, over every team
  std::size_t defaultComplete = 0, tunedComplete = 0;
  double defaultSeconds = 0, tunedSeconds = 0;  ///< EL's mean time per team
};

/// @brief The defaults' and the tuned settings' outcomes on the same teams (`robots[t]` robots
/// on team t) compared.
TuneComparison compareOutcomes(const std::vector<RunOutcome>& defaults, const std::vector<RunOutcome>& tuned,
                               const std::vector<int>& robots);

/// @brief How much one parameter mattered among the evaluated candidates.
struct ParamImportance {
  std::string key;
  /// @brief The spread (highest minus lowest) of the mean score of the candidates in each of
  /// the parameter's value bins, as a share of the spread of all the candidates' scores: 1,
  /// the bins alone span it; near 0, the parameter made no difference that shows.
  double spread = 0;
  /// @brief Spearman's rank correlation of the value with the score (positive: higher values
  /// scored worse); none for choices of names.
  std::optional<double> spearman;
  std::vector<std::pair<std::string, double>> bins;  ///< each bin's values and mean score
};

/// @brief Importance of each parameter of `space`: `params[i]` are candidate i's settings and
/// `scores[i]` its score (lower is better, e.g. its mean rank). Bins: one per value of a
/// choice; for a range, the candidates in value order split into equal-count bins (2-4, about
/// 3 candidates a bin). Sorted by spread, largest first.
std::vector<ParamImportance> parameterImportance(const std::vector<ParamDomain>& space,
                                                 const std::vector<nlohmann::json>& params,
                                                 const std::vector<double>& scores);

}  // namespace sbcorla
