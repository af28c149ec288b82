#pragma once
/// @file run_record.hpp
/// @brief What one run measured: one row of a study's CSV (docs/experiments.md lists the
/// columns). Figures come from the validator, not from the solver's own report.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sbcorla/experiment/run_spec.hpp"

namespace sbcorla {

/// @brief EL's figures in a learn or learn_then_eca run.
struct LearnFigures {
  double preprocessSeconds = 0;                ///< initial population generated and evaluated
  int generations = 0;                         ///< after the initial population
  int maxNoImprovement = 0;                    ///< longest run of generations without a fitter best
  std::optional<double> perGenerationSeconds;  ///< (EL time - initial) / generations
  double totalSeconds = 0;                     ///< EL's elapsed time
  double harvestSeconds = 0;                   ///< first-level chunks (Algorithm 4)
  double secondLevelSeconds = 0;               ///< second-level chunks built from them
  std::size_t chunks = 0;                      ///< distinct first-level chunks harvested
  std::size_t assigned = 0;
  double cost = 0;
  std::size_t edges = 0;  ///< complexity: the edges of EL's best solution
  bool complete = false;
  std::string stop;  ///< why EL stopped
};

/// @brief One run's row.
struct RunRecord {
  RunSpec spec;
  std::string status;                       ///< the (online) solver's SolveStatus name, or "error"
  std::string stoppedBy;                    ///< completed, time limit, cancelled, first solution, ...
  double parseSeconds = 0;                  ///< reading the generated team and task back from YAML text
  std::optional<double> preprocessSeconds;  ///< the solver's pre-processing (Table 5.2)
  std::optional<double> firstSolutionSeconds;
  double totalSeconds = 0;
  double cost = 0;
  double successProbability = 1;
  std::size_t assigned = 0;
  bool complete = false;
  bool valid = false;  ///< every solution of the run passed the validator
  std::uint64_t iterations = 0;
  std::optional<LearnFigures> learn;
  std::optional<std::uint64_t> testSeed;  ///< learn_then_eca: the seed of the team ECA solved
  std::string traceFile;                  ///< relative to the CSV's directory
  std::string note;                       ///< violations, errors, warnings

  /// @brief The cells, in recordColumns() order.
  [[nodiscard]] std::vector<std::string> cells() const;
};

/// @brief The CSV header: identityColumns(), then the measured columns.
const std::vector<std::string>& recordColumns();

}  // namespace sbcorla
