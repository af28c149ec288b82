#pragma once
/// @file tune.hpp
/// @brief `sbcorla tune`: successive halving over EL's parameters, per application, on the
/// study runner. Each round is a Study of EL runs (every surviving candidate on the round's
/// training teams) handed to a StudyExecutor (threads or the ranks of an mpirun); every round
/// writes into one CSV, and every score is computed from the rows read back from it, so a
/// rerun of the same tune resumes where it stopped and gives the same result.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sbcorla/experiment/runner.hpp"
#include "sbcorla/experiment/tune_plan.hpp"
#include "sbcorla/experiment/tune_score.hpp"
#include "sbcorla/experiment/tune_spec.hpp"

namespace sbcorla {

/// @brief One round of one application.
struct TuneRoundResult {
  std::size_t seeds = 0;               ///< training seeds of the round (every size)
  std::vector<CandidateScore> scores;  ///< every candidate ranked in the round, best first
  std::vector<int> kept;               ///< the ids going on to the next round (the defaults always do)
};

/// @brief What the tuning found for one application.
struct TuneAppResult {
  Application app = Application::A;
  std::vector<TuneRoundResult> rounds;
  int best = 0;                 ///< the chosen candidate (0: the defaults stayed best)
  CandidateScore bestScore;     ///< on the last round's teams (every training team)
  CandidateScore defaultScore;  ///< the defaults on the same teams
  TuneComparison train;         ///< the choice against the defaults, paired, on every training team
  /// @brief From round 0, where every candidate ran on the same teams: each parameter's
  /// importance for the candidates' mean rank.
  std::vector<ParamImportance> importance;
  std::optional<TuneComparison> test;  ///< when the tune file has test teams
};

struct TuneResult {
  std::vector<TuneCandidate> candidates;
  std::vector<TuneRound> schedule;
  std::vector<TuneAppResult> apps;  ///< complete only when not cancelled
  bool cancelled = false;
  std::size_t runsDone = 0;  ///< runs this invocation executed
  std::size_t invalid = 0;   ///< of those, with valid false (a solution the validator rejects, or an error)
};

/// @brief Where the tuning stands, for progress displays.
struct TuneHooks {
  /// @brief Before each study: its label ("round 2/3", "test"), the runs still to do (the
  /// study handed to the executor) and the runs it has in all.
  std::function<void(const std::string& label, const Study& pending, std::size_t total)> phaseStarted;
  /// @brief After each study, with what it did.
  std::function<void(const std::string& label, const StudySummary& summary)> phaseFinished;
};

/// @brief Runs the tune: the rounds of halvingSchedule(spec), then the test comparison, each
/// through `executor` into `log` (header recordColumns()). Runs already in the log's file are
/// not handed to the executor. Stops at the first study the executor reports cancelled
/// (`cancelled` set; a rerun resumes). Throws std::runtime_error when a run the scores need is
/// missing from the CSV after its study finished (an executor that skipped it).
TuneResult tune(const TuneSpec& spec, CsvLog& log, const RunnerOptions& options, const StudyExecutor& executor,
                const TuneHooks& hooks = {});

}  // namespace sbcorla
