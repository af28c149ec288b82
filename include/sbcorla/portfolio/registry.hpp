#pragma once
/// @file registry.hpp
/// @brief Maps `--algo` names to solvers. Each entry's parameters come from the solver's
/// parameter table (util/param_table.hpp): a JSON object of its keys, unknown keys and
/// bad values rejected with the parameter named. A solver that learns from a store gets an
/// opened one in its SolverContext: no solver knows where a store lives.

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/search/solver.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief What a solver is built with beside its parameters.
struct SolverContext {
  /// The learned store the solver reads (null: none). Shared: the portfolio's members read
  /// one store from several threads (learned_store.hpp allows it).
  std::shared_ptr<LearnedStore> store;
};

/// @brief How a solver uses a learned store.
enum class StoreUse {
  None,      ///< never
  Reads,     ///< reads one when given, runs without
  Requires,  ///< cannot do anything useful without one (a portfolio runs it only with one)
};

struct SolverEntry {
  std::string_view name;
  std::string summary;
  std::vector<ParamInfo> parameters;  ///< what `make` accepts, in the table's order
  std::function<std::unique_ptr<Solver>(const nlohmann::json& params, const SolverContext& context)> make;
  /// The JSON value of `--set KEY=VALUE` text, as the parameter's type wants.
  std::function<nlohmann::json(const std::string& key, std::string_view text)> valueFromText;
  /// Parameters a portfolio sets when it runs this solver as a member.
  nlohmann::json asMember = nlohmann::json::object();
  StoreUse store = StoreUse::None;
  /// The store a front end opens for it when none is named (empty: none).
  std::string_view defaultStore;
  /// A front end counts the uses of the stored chunks its plan is made of (chunk_use.hpp).
  bool recordsChunkUse = false;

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
std::unique_ptr<Solver> makeSolver(std::string_view name, const nlohmann::json& params = nlohmann::json::object(),
                                   const SolverContext& context = {});

/// @brief `solver` as the registry hands it out: under a task's min_success, unless the
/// solver opts in (Solver::provesUnderMinSuccess), its Optimal becomes Feasible and its
/// bound is dropped.
std::unique_ptr<Solver> guardMinSuccess(std::unique_ptr<Solver> solver);

/// @brief Every solver's parameters as a Markdown section per solver (docs/parameters.md).
std::string parametersMarkdown();

}  // namespace sbcorla
