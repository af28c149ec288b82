#pragma once
/// @file problem_reader.hpp
/// @brief Reads team and task YAML files (spec section 2), enforcing every rule with an
/// InputError that names file, line and value.

#include <filesystem>
#include <optional>
#include <string>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team.hpp"

namespace sbcorla {

/// @brief A parsed file: a team, and a task when the file holds one (`team:` + `task:`).
struct ParsedTeamFile {
  Team team;
  std::optional<Task> task;
};

/// @brief Parses the text of a team file (or of a combined team + task file).
/// `source` names the file in error messages.
ParsedTeamFile parseTeamText(const std::string& text, const std::string& source);

/// @brief Parses the text of a task file against `team`.
Task parseTaskText(const std::string& text, const std::string& source, const Team& team);

/// @brief Reads a team file from disk (a combined file also yields its task).
ParsedTeamFile readTeamFile(const std::filesystem::path& path);

/// @brief Reads a task file from disk.
Task readTaskFile(const std::filesystem::path& path, const Team& team);

/// @brief Reads a problem: `teamPath` is a team file, or a combined file when `taskPath`
/// is empty. Giving a task file for a combined file is an error (the task would be
/// ambiguous).
Problem readProblem(const std::filesystem::path& teamPath, const std::optional<std::filesystem::path>& taskPath);

/// @brief A problem from texts, by readProblem's rules: `teamText` is a team, or a combined
/// team + task when `taskText` is absent. `teamSource` and `taskSource` name the texts in
/// error messages (e.g. "<team>").
Problem parseProblemText(const std::string& teamText, const std::string& teamSource,
                         const std::optional<std::string>& taskText, const std::string& taskSource);

}  // namespace sbcorla
