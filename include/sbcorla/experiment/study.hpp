#pragma once
/// @file study.hpp
/// @brief A study: a YAML description of runs (applications, team sizes, seeds,
/// algorithms, parameter grids, time limits) in named variants (`quick`, `full`), expanded
/// into the list of runs of one variant. Every mistake is an InputError naming the file,
/// the line and the key (docs/experiments.md has the format).

#include <filesystem>
#include <string>
#include <vector>

#include "sbcorla/experiment/run_spec.hpp"

namespace sbcorla {

/// @brief One variant of a study, expanded.
struct Study {
  std::string name;                   ///< `study:` (default: the file's stem)
  std::string description;            ///< `description:`
  std::vector<std::string> figures;   ///< `figures:` (dissertation figure numbers, for reports)
  std::string variant;                ///< the variant expanded
  std::vector<RunSpec> runs;          ///< in the order the study lists them
  std::vector<std::string> warnings;  ///< e.g. optional algorithms this build lacks
};

/// @brief Parses a study's text and expands `variant`. `source` names it in errors.
/// Algorithms and their parameters are checked against the solver registry here, so a
/// study that loads runs (an unknown algorithm or parameter is an error at its line).
Study parseStudy(const std::string& text, const std::string& source, const std::string& variant);
/// @brief Reads and parses a study file.
Study loadStudy(const std::filesystem::path& file, const std::string& variant);

}  // namespace sbcorla
