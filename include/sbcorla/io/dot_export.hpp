#pragma once
/// @file dot_export.hpp
/// @brief Graphviz drawing of a team solution: nodes grouped by robot, edges labelled
/// with the type they carry, links between robots dashed.

#include <filesystem>
#include <string>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla {

/// @brief DOT text for a solution. Every robot appears as a cluster with its goal node
/// (double border when the robot is assigned).
std::string solutionToDot(const Problem& problem, const TeamSolution& solution);

/// @brief Whether Graphviz `dot` can be run.
bool graphvizAvailable();

/// @brief Renders `dotFile` to `outFile` with `dot -T<format>`; false (and no output
/// file) when dot is missing or fails.
bool renderDot(const std::filesystem::path& dotFile, const std::filesystem::path& outFile,
               const std::string& format = "svg");

}  // namespace sbcorla
