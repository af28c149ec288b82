#pragma once
/// @file problem_writer.hpp
/// @brief Writes teams and tasks as the YAML of spec section 2 (one line per schema and
/// robot, readable and diff-friendly). What is written reads back to an equal problem.

#include <filesystem>
#include <string>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team.hpp"

namespace sbcorla {

/// @brief The team file text. `header` is emitted as leading '#' comment lines.
std::string teamToYaml(const Team& team, const std::string& header = {});
/// @brief The task file text.
std::string taskToYaml(const Team& team, const Task& task, const std::string& header = {});

/// @brief Writes DIR/team.yaml and DIR/task.yaml (each atomically), creating DIR.
void writeProblemFiles(const std::filesystem::path& dir, const Problem& problem, const std::string& header = {});

}  // namespace sbcorla
