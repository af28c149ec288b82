#pragma once
/// @file chunk_json.hpp
/// @brief First-level chunks as JSON (the repository's storage and `chunks export`).

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/chunk.hpp"

namespace sbcorla {

nlohmann::ordered_json chunkToJson(const FirstLevelChunk& chunk);
/// @brief Throws std::invalid_argument naming what is malformed.
FirstLevelChunk chunkFromJson(const nlohmann::json& j);

}  // namespace sbcorla
