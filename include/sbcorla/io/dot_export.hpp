#pragma once
/// @file dot_export.hpp
/// @brief Graphviz drawing of a team solution: nodes grouped by robot, edges labelled
/// with the type they carry, links between robots dashed.

#include <cstddef>
#include <filesystem>
#include <string>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla {

/// @brief DOT text for a solution. Every robot appears as a cluster with its goal node
/// (double border when the robot is assigned).
std::string solutionToDot(const Problem& problem, const TeamSolution& solution);

/// @brief The nodes a drawing of `solution` has: its schema instances and one goal per robot.
[[nodiscard]] std::size_t drawnNodeCount(const Problem& problem, const TeamSolution& solution);

/// @brief Graphviz's layout grows faster than the drawing: about 1 s at 1,800 nodes and 70 s
/// at 9,000 on one core. Past this many nodes the commands write the DOT file only.
inline constexpr std::size_t kDefaultMaxRenderedNodes = 2500;

/// @brief Whether Graphviz `dot` can be run.
bool graphvizAvailable();

enum class RenderOutcome {
  Rendered,         ///< the output file was written
  GraphvizMissing,  ///< no `dot` on PATH
  Failed,           ///< dot exited with an error
  TimedOut,         ///< dot ran past the time limit and was killed
};

/// @brief Renders `dotFile` to `outFile` with `dot -T<format>` (the output replaced
/// atomically; nothing written unless Rendered). `dot` is killed past `timeLimitSeconds`,
/// and when this process dies, so that no drawing outlives the command.
RenderOutcome renderDot(const std::filesystem::path& dotFile, const std::filesystem::path& outFile,
                        const std::string& format = "svg", double timeLimitSeconds = 120);

}  // namespace sbcorla
