#pragma once
// The command-line flags of the solvers' parameters, generated from their parameter tables
// (ParamInfo::flag: EL's one-letter tags of Table A.3), shared by `solve` and `learn`, and
// the hooks that report a search's warnings and generations on stderr.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "sbcorla/model/team.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/search/solver.hpp"

namespace sbcorla::cli {

/// A parameter's own flag (ParamInfo::flag): the option, the key it sets, how, and the text
/// given (for a value flag).
struct ParamFlag {
  CLI::Option* option = nullptr;
  std::string key;
  FlagKind kind = FlagKind::Value;
  std::string text;
};
using ParamFlags = std::vector<std::unique_ptr<ParamFlag>>;

/// Adds an option for each parameter of `params` that has a flag not in `flags` yet.
void addParamFlags(CLI::App* app, const std::vector<ParamInfo>& params, const std::string& group, ParamFlags& flags);

/// The value of flag `f` (given) as JSON, its text read by `fromText` as the table reads it.
nlohmann::json flagValue(const ParamFlag& f,
                         const std::function<nlohmann::json(const std::string&, std::string_view)>& fromText);

struct SolverFlags {
  ParamFlags flags;                        ///< one per distinct flag of any registered solver
  bool needSumSchema = false;              // -f: print the number of schema instances and exit
  std::optional<int> maxSubteam, maxHelp;  // -a, -b: override the team's limits (every solver)
};

/// Adds every registered solver's flags (grouped by solver), and -f, -a, -b.
void addSolverFlags(CLI::App* app, SolverFlags& flags);

/// Adds the value of each flag given to `params`; the error message ("--population applies
/// to --algo el only (got --algo ca)") when `entry` does not take one of them.
std::optional<std::string> applySolverFlags(const SolverEntry& entry, const SolverFlags& flags, nlohmann::json& params);

/// Warnings to stderr always; one line per generation when `showProgress`; each generation
/// also appended to `trace` when given.
SearchHooks reportingHooks(const Team& team, bool showProgress, std::vector<GenerationReport>* trace = nullptr);

/// "exact, hybrid and sensors": the algorithms whose entry `has`, in alphabetical order.
std::string algorithmsWhere(const std::function<bool(const SolverEntry&)>& has);
/// The algorithms that take parameter `key`.
std::string algorithmsTaking(std::string_view key);

}  // namespace sbcorla::cli
