#pragma once
/// @file eca_v2.hpp
/// @brief ECA v.2 (the dissertation's Appendix A.4): team solutions built from both chunks
/// and schemas, so that a team with a robot type or an information type that no chunk
/// covers is still solved. ECA first serves every robot its chunks can serve; CA then
/// serves the others from schemas (Algorithm 1's potential solutions), reusing what the
/// chunks put in place; when that cannot complete the team, CA alone tries from scratch.
/// The answer is the best of these in the order of solutions.

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/eca.hpp"
#include "sbcorla/search/asymtre.hpp"

namespace sbcorla {

/// @brief Parameters of ECA v.2: ECA's, CA's, and the share of a time limit for chunks.
struct EcaV2Params {
  EcaParams eca;
  CaParams ca;
  double chunkShare = 0.5;  ///< of the time left, the most the chunk phase may take
  /// @brief Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// @brief The parameter table of ECA v.2 (ECA's keys, `ca_trials`, `chunk_share`).
const ParamTable<EcaV2Params>& ecaV2ParamTable();

class EcaV2Solver final : public Solver {
 public:
  /// @brief Reads its chunks from `store` (none: the schemas serve every robot).
  explicit EcaV2Solver(EcaV2Params params, std::shared_ptr<const LearnedStore> store = nullptr);
  /// @brief Uses these chunks instead of reading the repository (tests, embedding).
  EcaV2Solver(EcaV2Params params, std::vector<FirstLevelChunk> chunks);
  [[nodiscard]] std::string_view name() const override { return "eca2"; }
  [[nodiscard]] std::string summary(const SolveResult& result) const override;
  /// @brief Stats: `chunk_assigned` (robots ECA served), `schema_assigned` (robots then
  /// served from schemas), `best_from` ("chunks", "chunks+schemas" or "schemas"), and
  /// ECA's own figures under `eca`, `repository_found` (whether it had chunks or a store).
  /// No store means no chunks, not an error.
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;
  /// @brief ECA's warnings (chunks skipped) are passed on.
  void setHooks(SearchHooks hooks) override { hooks_ = std::move(hooks); }

 private:
  EcaV2Params params_;
  SearchHooks hooks_;
  std::shared_ptr<const LearnedStore> store_;
  std::optional<std::vector<FirstLevelChunk>> chunks_;
};

}  // namespace sbcorla
