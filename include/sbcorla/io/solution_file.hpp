#pragma once
/// @file solution_file.hpp
/// @brief The solution file (spec section 4): JSON in, JSON out, and the check that
/// resolves a file against a problem and validates it.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"
#include "sbcorla/model/validator.hpp"

namespace sbcorla {

inline constexpr const char* kSolutionFormat = "sbcorla-solution/1";

/// @brief A solution file as written, names unresolved.
struct SolutionDocument {
  struct Node {
    std::string id, robot, schema, role, about;  ///< role/about empty when absent
  };
  struct Edge {
    std::string from, to, info;
  };
  std::string algorithm;
  std::vector<Node> nodes;
  std::vector<Edge> edges;
  // Figures as reported by the writer; absent ones are not checked.
  std::optional<std::vector<std::string>> assigned;
  std::optional<bool> complete;
  std::optional<double> cost;
  std::optional<double> successProbability;
  /// What the writer judged the graph with (`judged_with`): the task's min_success and the
  /// success estimates that override declared successes. Absent: declared successes.
  struct JudgedWith {
    struct Estimate {
      std::string robot, schema;
      double success = 1;
    };
    std::optional<double> minSuccess;
    std::vector<Estimate> estimates;
  };
  std::optional<JudgedWith> judgedWith;
  nlohmann::json stats = nlohmann::json::object();
};

/// @brief Parses solution JSON; malformed files raise InputError (source, line, message).
SolutionDocument parseSolutionText(const std::string& text, const std::string& source);
/// @brief Reads a solution file from disk.
SolutionDocument readSolutionFile(const std::filesystem::path& path);

/// @brief The graph of a document, with every name it could not resolve reported as a
/// `reference` violation (such nodes and their edges are left out of `solution`).
struct ResolvedSolution {
  TeamSolution solution;
  std::vector<Violation> problems;
};
ResolvedSolution resolveSolution(const Problem& problem, const SolutionDocument& doc);

/// @brief A solver's start read from `path`: its graph for `problem`. Throws InputError when
/// the file cannot be read, std::invalid_argument ("path: message") for a name it cannot
/// resolve. Its validity is the caller's to check.
TeamSolution readStartSolution(const Problem& problem, const std::string& path);

/// @brief The estimates a document records (`judged_with`), resolved against `problem`:
/// nullopt without a record; every robot or schema it cannot name is a `reference`
/// violation added to `problems`.
std::optional<SuccessEstimates> recordedEstimates(const Problem& problem, const SolutionDocument& doc,
                                                  std::vector<Violation>& problems);

/// @brief Resolves, validates, and compares the reported figures with the computed ones.
/// The graph is judged with the task's min_success and, when the document records
/// estimates (`judged_with`), with those instead of the problem's.
ValidationReport checkSolution(const Problem& problem, const SolutionDocument& doc);

/// @brief Serialises a solution with its figures (computed, never trusted from callers);
/// with a min_success or estimates, `judged_with` records them.
nlohmann::ordered_json solutionToJson(const Problem& problem, const TeamSolution& solution,
                                      const std::string& algorithm,
                                      const nlohmann::json& stats = nlohmann::json::object());
/// @brief The text of solutionToJson(...).dump(1) and a newline, byte for byte, written
/// without building the document (a large team's file is written in a fraction of the time).
std::string solutionText(const Problem& problem, const TeamSolution& solution, const std::string& algorithm,
                         const nlohmann::json& stats = nlohmann::json::object());
/// @brief The same with `figures` as the validator computed them for `solution` (a caller
/// that has just validated it need not compute them again).
std::string solutionText(const Problem& problem, const TeamSolution& solution, const SolutionFigures& figures,
                         const std::string& algorithm, const nlohmann::json& stats);
/// @brief Writes solutionText(...) to `path` atomically.
void writeSolutionFile(const std::filesystem::path& path, const Problem& problem, const TeamSolution& solution,
                       const std::string& algorithm, const nlohmann::json& stats = nlohmann::json::object());
/// @brief Writes solutionText(problem, solution, figures, ...) to `path` atomically.
void writeSolutionFile(const std::filesystem::path& path, const Problem& problem, const TeamSolution& solution,
                       const SolutionFigures& figures, const std::string& algorithm, const nlohmann::json& stats);

}  // namespace sbcorla
