#pragma once
// Which chunks LearnedStore::prune removes, from the rows without their bodies: the rules,
// once for every backend (each reads the rows and deletes the chosen ones its own way).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sbcorla/chunks/store_types.hpp"

namespace sbcorla {

/// One stored chunk without its body: what pruning needs.
struct PruneRow {
  std::int64_t id = 0;
  std::string key, outputType, fingerprint;
  double cost = 0;
  std::vector<std::string> signatures;  ///< store_rows::needsText of each role, in role order
  ChunkUsage usage;
};

/// What prune(capacity) removes of `rows` (in storage order): `removed` gets one flag per row.
PruneResult choosePruned(const std::vector<PruneRow>& rows, std::optional<std::size_t> capacity,
                         std::vector<bool>& removed);

}  // namespace sbcorla
