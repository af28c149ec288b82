#pragma once
/// @file eca.hpp
/// @brief ECA and ERA (Algorithm 5): online search with learned chunks. Second-level
/// chunks are built per robot type from the relevant first-level chunks of the repository
/// (chunk_library.hpp); the robots are then visited in orderings of their *types* (each
/// distinct multiset permutation once, n!/(t1!...tm!)) and each robot takes the first
/// second-level chunk that can be bound to real helpers (chunk_assembler.hpp). ECA tries
/// the chunks best first and the orderings in lexicographic order; ERA tries both at
/// random, seeded. The chunks come from an opened store (learned_store.hpp), or are given.
/// Anytime: the best solution in the order of solutions so far. Robots of a
/// type that no chunk covers stay unassigned and are reported (SolveStats::extra "uncovered").

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/chunk_library.hpp"
#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/search/solver.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief Parameters of ECA and ERA.
struct EcaParams {
  std::uint64_t trials = 0;      ///< orderings; 0: all (ECA), ERA default 10000
  std::uint64_t seed = 1;        ///< ERA only
  std::size_t maxBindings = 32;  ///< helper bindings tried per chunk part
  /// Pseudo-observations of a chunk's declared success against its record (chunk_record.hpp);
  /// an online session passes its accommodation's prior strength.
  double priorStrength = 10;
  ChunkLibraryLimits limits;
  /// @brief Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// @brief The parameter tables of ECA (`trials`, `max_bindings`, `prior_strength`) and
/// ERA (and `seed`).
const ParamTable<EcaParams>& ecaParamTable();
const ParamTable<EcaParams>& eraParamTable();

/// @brief ECA (`randomised` false) or ERA (true).
class ChunkSearchSolver final : public Solver {
 public:
  /// @brief Reads the relevant chunks and their records from `store` when it solves (only
  /// reads; no store: no chunks, every robot uncovered).
  ChunkSearchSolver(EcaParams params, bool randomised, std::shared_ptr<const LearnedStore> store = nullptr);
  /// @brief Uses these chunks instead of reading the repository (tests, embedding), and
  /// these records (by chunk key) instead of the repository's.
  ChunkSearchSolver(EcaParams params, bool randomised, std::vector<FirstLevelChunk> chunks, ChunkRecords records = {});

  [[nodiscard]] std::string_view name() const override { return randomised_ ? "era" : "eca"; }
  [[nodiscard]] std::string summary(const SolveResult& result) const override;
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;
  void setHooks(SearchHooks hooks) override { hooks_ = std::move(hooks); }

 private:
  EcaParams params_;
  bool randomised_;
  SearchHooks hooks_;
  std::shared_ptr<const LearnedStore> store_;
  std::optional<std::vector<FirstLevelChunk>> chunks_;
  ChunkRecords records_;
};

}  // namespace sbcorla
