#pragma once
/// @file chunk_exchange.hpp
/// @brief The chunk exchange format: what `sbcorla chunks export` writes and `import`
/// reads, to move what was learned between repositories. JSON (`sbcorla-chunks/1`: the
/// first-level chunks with their usage figures, and the coalition templates), or the text
/// format of the dissertation's Figure 4.2 (extended with coalitions).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/chunk_record.hpp"
#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/store_types.hpp"

namespace sbcorla::service {

/// @brief The format's name in its `format` field.
inline constexpr const char* kChunkExchangeFormat = "sbcorla-chunks/1";

/// @brief A chunk's usage figures as the format writes them.
nlohmann::ordered_json usageToJson(const ChunkUsage& usage);

/// @brief The JSON document of `chunks` (with usage) and `coalitions`, as text ending in a newline.
std::string chunkExchangeJson(const std::vector<StoredChunk>& chunks, const std::vector<CoalitionTemplate>& coalitions);
/// @brief The text document (Figure 4.2) of the chunks and coalitions.
std::string chunkExchangeText(const std::vector<StoredChunk>& chunks, const std::vector<CoalitionTemplate>& coalitions);

/// @brief What an exchange document holds.
struct ChunkExchange {
  std::vector<FirstLevelChunk> chunks;
  std::vector<ChunkOutcomes> records;  ///< the chunks with execution evidence (trials > 0)
  std::vector<CoalitionTemplate> coalitions;
};

/// @brief Reads a document of either format (detected: text starts with '$' or '#');
/// throws InputError naming `source` (and the line, where the reader knows it).
ChunkExchange parseChunkExchange(const std::string& content, const std::string& source);

}  // namespace sbcorla::service
