#pragma once
// What `solve` and `learn` share about choosing a solver: `--set KEY=VALUE` turned into the
// solver's parameters, and the progress lines of a search.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/model/team.hpp"
#include "sbcorla/portfolio/registry.hpp"

namespace sbcorla::cli {

/// Adds each `--set KEY=VALUE` to `params` as the parameter's type wants; the error message
/// (naming the setting and the keys the algorithm has) when one is malformed or unknown.
std::optional<std::string> applySettings(const SolverEntry& entry, const std::vector<std::string>& settings,
                                         nlohmann::json& params);

/// "A of N robots assigned, cost C, success probability P".
std::string figuresLine(const Team& team, const SolutionFigures& f);

/// One stderr line per progress event: "[  1.23 s] source: figures".
ProgressFn progressLines(const Team& team);

}  // namespace sbcorla::cli
