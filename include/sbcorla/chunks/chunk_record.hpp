#pragma once
/// @file chunk_record.hpp
/// @brief How chunks fared when executed (online accommodation, issue 19), and the posterior
/// success that ranks them: a chunk that fails in practice is tried after an equally cheap
/// one that works, and not placed at all once its posterior is under the task's min_success.

#include <cstdint>
#include <map>
#include <string>

namespace sbcorla {

/// @brief Trials and successes of one chunk (a trial: every node of the chunk's flow got an
/// outcome; a success: all of them succeeded).
struct ChunkRecord {
  std::int64_t trials = 0, successes = 0;
};

/// @brief Records by chunk key (FirstLevelChunk::key()).
using ChunkRecords = std::map<std::string, ChunkRecord>;

/// @brief What ranks chunks beyond their cost: their records and the prior strength.
struct ChunkRanking {
  ChunkRecords records;
  double priorStrength = 10;  ///< k, as accommodation's (> 0)
};

/// @brief The posterior success of a chunk: `declared` (the product of its nodes' declared
/// success) weighed as `priorStrength` pseudo-observations against its record,
/// (k * declared + successes) / (k + trials). Without trials, `declared`.
inline double chunkPosterior(double declared, const ChunkRecord& record, double priorStrength) {
  return (priorStrength * declared + static_cast<double>(record.successes)) /
         (priorStrength + static_cast<double>(record.trials));
}

}  // namespace sbcorla
