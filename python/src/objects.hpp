#pragma once
// The objects the extension's files share: a problem, and a solution of one problem.

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla::python {

/// A problem, shared (never changed) by the solutions and searches that refer to it.
struct PyProblem {
  std::shared_ptr<const Problem> problem;
};

/// A solution graph of one problem, with the algorithm and stats its file records. A
/// solution read from a document keeps the document, so that check() judges it as
/// `sbcorla check` judges the file (its reported figures too).
struct PySolution {
  std::shared_ptr<const Problem> base;     // the problem it was made for
  std::shared_ptr<const Problem> problem;  // that, with the document's recorded estimates if any
  TeamSolution graph;
  std::string algorithm;
  nlohmann::json stats = nlohmann::json::object();
  std::shared_ptr<const SolutionDocument> document;

  [[nodiscard]] nlohmann::ordered_json toJson() const { return solutionToJson(*problem, graph, algorithm, stats); }
  /// The text writeSolutionFile writes.
  [[nodiscard]] std::string text() const { return toJson().dump(1) + "\n"; }
};

/// `solution` for `problem`: itself when it was made for that problem object, else read
/// again from its JSON against `problem` (names must resolve there).
PySolution forProblem(const PyProblem& problem, const PySolution& solution);

}  // namespace sbcorla::python
