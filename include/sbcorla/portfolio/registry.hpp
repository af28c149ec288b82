#pragma once
/// @file registry.hpp
/// @brief Maps `--algo` names to solvers. Each entry's parameters come from the solver's
/// parameter table (util/param_table.hpp): a JSON object of its keys, unknown keys and
/// bad values rejected with the parameter named. A solver that learns from a store gets an
/// opened one in its SolverContext: no solver knows where a store lives.

#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/evolve/island_exchange.hpp"
#include "sbcorla/search/solver.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief What a solver takes and can do, declared once in its registry entry: callers
/// (the command, the portfolio, the experiment runner, the Python module) ask these instead
/// of checking names.
struct SolverCapabilities {
  bool seeded = false;              ///< takes `seed`: the same seed and input give the same result
  bool startable = false;           ///< takes `start`, a solution file to start from
  bool provesBounds = false;        ///< may prove optimality and report a bound (SolveResult::bound)
  bool portfolioMember = true;      ///< may run as a member of a portfolio
  bool portfolio = false;           ///< runs registered solvers as members: takes `NAME.KEY` for member NAME
  bool reportsGenerations = false;  ///< calls SearchHooks::generation (a trace) and ends by its own budget
  bool recordsChunkUse = false;     ///< its plans are made of stored chunks, whose uses are counted after it
  bool readsChunks = false;         ///< plans from first-level chunks (a repository learned from one plan serves it)
};

/// @brief What a solver is built with beside its parameters.
struct SolverContext {
  /// The learned store the solver reads (null: none). Shared: the portfolio's members read
  /// one store from several threads (learned_store.hpp allows it).
  std::shared_ptr<LearnedStore> store;
  /// The processes EL's islands are spread over (null: this process runs them all). Only
  /// the solver a front end runs gets one, never a portfolio's members.
  std::shared_ptr<IslandExchange> islands;
};

/// @brief How a solver uses a learned store.
enum class StoreUse {
  None,      ///< never
  Reads,     ///< reads one when given, runs without
  Requires,  ///< cannot do anything useful without one (a portfolio runs it only with one)
};

struct SolverEntry {
  std::string name;
  std::string summary;
  std::vector<ParamInfo> parameters;  ///< what `make` accepts, in the table's order
  std::function<std::unique_ptr<Solver>(const nlohmann::json& params, const SolverContext& context)> make;
  /// The JSON value of `--set KEY=VALUE` text, as the parameter's type wants.
  std::function<nlohmann::json(const std::string& key, std::string_view text)> valueFromText;
  /// Parameters a portfolio sets when it runs this solver as a member.
  nlohmann::json asMember = nlohmann::json::object();
  StoreUse store = StoreUse::None;
  /// The store a front end opens for it when none is named (empty: none).
  std::string defaultStore;
  SolverCapabilities can;

  /// @brief Whether `make` takes `key`: a key of its table or, for a portfolio, `NAME.KEY`
  /// where NAME is a registered solver that may be a member and takes KEY.
  [[nodiscard]] bool accepts(std::string_view key) const;
};

/// @brief An entry whose parameters are those of `table` and whose solver is `build(P)` or
/// `build(P, context)`, wrapped by guardMinSuccess. The table must outlive the entry (a
/// function-local static).
template <class P, class Build>
SolverEntry makeSolverEntry(std::string name, std::string summary, const ParamTable<P>& table, Build build,
                            SolverCapabilities can = {});

/// @brief Adds `entry` to the registry, after the built-in solvers (a solver of a library or
/// a test); throws std::invalid_argument for a name already taken, and std::logic_error for
/// capabilities its parameters contradict (`seeded` without a `seed` key, ...). Entries are
/// never removed; register before solving starts (not concurrently with lookups).
void registerSolver(SolverEntry entry);

/// @brief Every registered solver, in a fixed order (the built-in ones first). References
/// to entries stay valid as solvers are registered.
const std::deque<SolverEntry>& solverRegistry();

/// @brief The entry named `name`, or null.
const SolverEntry* findSolver(std::string_view name);

/// @brief The registered names, comma-separated ("ca, ra, ...").
std::string solverNames();
/// @brief The names of the solvers with capability `can` ("eca, era"), comma-separated.
std::string solversWith(bool SolverCapabilities::*can);

/// @brief Builds solver `name` with `params` (e.g. {"trials": 100, "seed": 3}); throws
/// std::invalid_argument for an unknown name, an unknown parameter or a bad value.
std::unique_ptr<Solver> makeSolver(std::string_view name, const nlohmann::json& params = nlohmann::json::object(),
                                   const SolverContext& context = {});

/// @brief `solver` as the registry hands it out: under a task's min_success, unless the
/// solver opts in (Solver::provesUnderMinSuccess), its Optimal becomes Feasible and its
/// bound is dropped.
std::unique_ptr<Solver> guardMinSuccess(std::unique_ptr<Solver> solver);

/// @brief `params` for portfolio `entry` split into its own keys and, for each member NAME
/// given `NAME.KEY`, that member's keys (`{"ra": {"unserved_first": 0.3}}`); throws
/// std::invalid_argument for a `NAME.KEY` that no member-capable solver NAME takes.
std::pair<nlohmann::json, nlohmann::json> splitMemberParams(const SolverEntry& entry, const nlohmann::json& params);

/// @brief The JSON value of `--set KEY=VALUE` text for `entry`, `KEY` possibly `NAME.KEY`.
nlohmann::json settingValue(const SolverEntry& entry, const std::string& key, std::string_view text);

/// @brief Every solver's parameters as a Markdown section per solver (docs/parameters.md).
std::string parametersMarkdown();
/// @brief One section of parametersMarkdown(): a heading, the summary and the table.
std::string parameterSectionMarkdown(std::string_view name, std::string_view summary,
                                     const std::vector<ParamInfo>& parameters);

template <class P, class Build>
SolverEntry makeSolverEntry(std::string name, std::string summary, const ParamTable<P>& table, Build build,
                            SolverCapabilities can) {
  SolverEntry e;
  e.name = std::move(name);
  e.summary = std::move(summary);
  e.parameters = table.info();
  e.make = [&table, build](const nlohmann::json& params, const SolverContext& context) -> std::unique_ptr<Solver> {
    if constexpr (std::is_invocable_v<const Build&, const P&, const SolverContext&>)
      return guardMinSuccess(build(table.fromJson(params), context));
    else
      return guardMinSuccess(build(table.fromJson(params)));
  };
  e.valueFromText = [&table](const std::string& key, std::string_view text) { return table.valueFromText(key, text); };
  e.can = can;
  return e;
}

}  // namespace sbcorla
