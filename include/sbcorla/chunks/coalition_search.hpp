#pragma once
/// @file coalition_search.hpp
/// @brief ECA3: a new team covered with coalition templates first (coalition.hpp), then
/// the robots they leave served from schemas by CA, reusing what the templates put in
/// place. A packing lays templates onto robots that can play their roles (capability.hpp),
/// each robot in one template at most, in an order of the templates: the first order is by
/// cost per robot served, the others are seeded perturbations of it. Every packing, with
/// and without CA's fill, is offered to the incumbent: anytime, best in the order of
/// solutions.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/search/solver.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief Parameters of ECA3.
struct Eca3Params {
  std::uint64_t orderings = 0;  ///< template orders packed (0: until the time limit; without one, 4096)
  std::uint64_t seed = 1;       ///< for the perturbed orders
  std::uint64_t caTrials = 1;   ///< CA orderings for the robots a packing leaves (>= 1)
  /// @brief Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// @brief The parameter table of ECA3 (`orderings`, `seed`, `ca_trials`).
const ParamTable<Eca3Params>& eca3ParamTable();

class CoalitionSearchSolver final : public Solver {
 public:
  /// @brief Reads its templates from `store` when it solves (only reads; no store: none).
  explicit CoalitionSearchSolver(Eca3Params params, std::shared_ptr<const LearnedStore> store = nullptr);
  /// @brief Uses these templates instead of reading the repository (tests, embedding).
  CoalitionSearchSolver(Eca3Params params, std::vector<CoalitionTemplate> templates);
  [[nodiscard]] std::string_view name() const override { return "eca3"; }
  [[nodiscard]] std::string summary(const SolveResult& result) const override;
  /// @brief Stats: `templates_offered`, `templates_relevant`, `packings`,
  /// `template_assigned` (robots the best packing's templates serve), `best_from`
  /// ("templates" or "templates+schemas"), `templates_rejected_malformed` (templates that
  /// break coalitionDefect's rules, or stored rows that cannot be read: skipped, with a
  /// warning).
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;
  void setHooks(SearchHooks hooks) override { hooks_ = std::move(hooks); }

 private:
  Eca3Params params_;
  SearchHooks hooks_;
  std::shared_ptr<const LearnedStore> store_;
  std::optional<std::vector<CoalitionTemplate>> templates_;
};

}  // namespace sbcorla
