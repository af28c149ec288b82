#pragma once
/// @file el_estimate.hpp
/// @brief What EL would need at a problem's size, estimated from the team alone before its
/// genome space exists: a genome holds every possible link, n(n-1) per channel, so at ten
/// thousand robots one genome is about 10^8 bits per channel and a population of 500
/// cannot exist; the first generation takes time in proportion to population x links.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "sbcorla/evolve/el_params.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/search/solver.hpp"

namespace sbcorla {

/// @brief EL's estimated needs; the constants behind them are this machine's (docs/scale.md).
struct ElEstimate {
  std::uint64_t connections = 0;  ///< the genome's bits: local, goal and link connections
  std::uint64_t spaceBytes = 0;   ///< the genome space and one pruner per worker
  std::uint64_t genomeBytes = 0;  ///< the population's share per individual (three generations alive)
  double spaceSeconds = 0;        ///< building the genome space and the pruners
  double genomeSeconds = 0;       ///< drawing and pruning one individual, on one thread
  std::size_t workers = 1;

  /// @brief Space and a population of `population`.
  [[nodiscard]] std::uint64_t bytes(std::size_t population) const {
    return spaceBytes + static_cast<std::uint64_t>(population) * genomeBytes;
  }
  /// @brief Space and a first generation of `population`, on the workers.
  [[nodiscard]] double seconds(std::size_t population) const;
  /// @brief The largest population (at most `population`) whose space and first generation
  /// fit `budget`; 0 when not even the space and two individuals do.
  [[nodiscard]] std::size_t fittingPopulation(std::size_t population, const ResourceBudget& budget) const;
};

/// @brief The estimate for `problem` (its limits as EL applies them) with `workers` threads.
ElEstimate estimateEl(const Problem& problem, std::size_t workers);

/// @brief "a population of 500 over 2.0e+08 connections needs about 37.5 GB, more than the
/// 8.9 GB left" or the same for seconds; nullopt when `population` fits `budget`.
std::optional<std::string> elMisfit(const ElEstimate& e, std::size_t population, const ResourceBudget& budget);

}  // namespace sbcorla
