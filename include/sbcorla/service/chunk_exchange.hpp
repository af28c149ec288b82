#pragma once
/// @file chunk_exchange.hpp
/// @brief The chunk exchange format: what `sbcorla chunks export` writes and `import`
/// reads, to move what was learned between repositories. JSON (`sbcorla-chunks/2`: the
/// first-level chunks with their usage figures, the coalition templates and accommodation's
/// evidence; an import restores all of it, see importChunkExchange), or the text format of
/// the dissertation's Figure 4.2 (extended with coalitions). An older `sbcorla-chunks/1`
/// document is still read, and imported as it always was.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/chunk_record.hpp"
#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/chunks/store_types.hpp"

namespace sbcorla::service {

/// @brief The format's name in its `format` field, as the export writes it.
inline constexpr const char* kChunkExchangeFormat = "sbcorla-chunks/2";
/// @brief The older format's name (no evidence; an import counts each chunk as one harvest).
inline constexpr const char* kChunkExchangeFormatV1 = "sbcorla-chunks/1";

/// @brief A chunk's usage figures as the format writes them.
nlohmann::ordered_json usageToJson(const ChunkUsage& usage);

/// @brief The JSON document of `chunks` (with usage), `coalitions` and `evidence` (sorted by
/// schema, robot type and robot, so that equal stores give equal documents), as text ending
/// in a newline.
std::string chunkExchangeJson(const std::vector<StoredChunk>& chunks, const std::vector<CoalitionTemplate>& coalitions,
                              const std::vector<EvidenceRow>& evidence = {});
/// @brief The text document (Figure 4.2) of the chunks and coalitions.
std::string chunkExchangeText(const std::vector<StoredChunk>& chunks, const std::vector<CoalitionTemplate>& coalitions);

/// @brief What an exchange document holds.
struct ChunkExchange {
  int version = 0;  ///< 2 or 1: the JSON format's version; 0: the text format
  std::vector<FirstLevelChunk> chunks;
  std::vector<ChunkUsage> usage;       ///< version 2: each chunk's figures, in the chunks' order
  std::vector<ChunkOutcomes> records;  ///< the chunks with execution evidence (trials > 0)
  std::vector<CoalitionTemplate> coalitions;
  std::vector<EvidenceRow> evidence;  ///< version 2: accommodation's evidence
};

/// @brief Reads a document of either format (detected: text starts with '$' or '#');
/// throws InputError naming `source` (and the line, where the reader knows it).
ChunkExchange parseChunkExchange(const std::string& content, const std::string& source);

/// @brief Stores what `exchange` holds in `store`, in one transaction (all or none).
/// Version 2: LearnedStore::importLearned (the figures restored into an empty store, merged
/// into present chunks; the evidence added). Version 1 and the text format: storeLearned of
/// the chunks (one harvest each), their trials and successes, and the templates.
LearnedResult importChunkExchange(LearnedStore& store, const ChunkExchange& exchange);

}  // namespace sbcorla::service
