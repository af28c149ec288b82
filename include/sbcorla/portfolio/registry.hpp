#pragma once
/// @file registry.hpp
/// @brief Maps `--algo` names to solvers. Each entry's parameters come from the solver's
/// parameter table (util/param_table.hpp): a JSON object of its keys, unknown keys and
/// bad values rejected with the parameter named.

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/search/solver.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

struct SolverEntry {
  std::string_view name;
  std::string summary;
  std::vector<ParamInfo> parameters;  ///< what `make` accepts, in the table's order
  std::function<std::unique_ptr<Solver>(const nlohmann::json& params)> make;
  /// The JSON value of `--set KEY=VALUE` text, as the parameter's type wants.
  std::function<nlohmann::json(const std::string& key, std::string_view text)> valueFromText;
  /// Parameters a portfolio sets when it runs this solver as a member.
  nlohmann::json asMember = nlohmann::json::object();
  /// The solver cannot run without a chunk repository (`repo`).
  bool needsRepository = false;

  [[nodiscard]] bool accepts(std::string_view key) const;
};

/// @brief Every registered solver, in a fixed order.
std::span<const SolverEntry> solverRegistry();

/// @brief The entry named `name`, or null.
const SolverEntry* findSolver(std::string_view name);

/// @brief The registered names, comma-separated ("ca, ra, ...").
std::string solverNames();

/// @brief Builds solver `name` with `params` (e.g. {"trials": 100, "seed": 3}); throws
/// std::invalid_argument for an unknown name, an unknown parameter or a bad value.
std::unique_ptr<Solver> makeSolver(std::string_view name, const nlohmann::json& params = nlohmann::json::object());

/// @brief `solver` as the registry hands it out: under a task's min_success, unless the
/// solver opts in (Solver::provesUnderMinSuccess), its Optimal becomes Feasible and its
/// bound is dropped.
std::unique_ptr<Solver> guardMinSuccess(std::unique_ptr<Solver> solver);

/// @brief Every solver's parameters as a Markdown section per solver (docs/parameters.md).
std::string parametersMarkdown();

}  // namespace sbcorla
