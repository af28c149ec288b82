#pragma once
/// @file island_codec.hpp
/// @brief Island reports as bytes, for an exchange between processes (the MPI one): the same
/// reports come out that went in, every double to the bit, so that a run spread over ranks
/// decides exactly what it would in one process.

#include <string>
#include <string_view>
#include <vector>

#include "sbcorla/evolve/island_exchange.hpp"

namespace sbcorla {

/// @brief `reports` as bytes (little-endian, versioned).
std::string encodeIslandReports(const std::vector<IslandReport>& reports);
/// @brief The reports `bytes` hold; std::runtime_error for bytes that are not such a message
/// (truncated, another version, a count beyond the bytes).
std::vector<IslandReport> decodeIslandReports(std::string_view bytes);
/// @brief Every process's reports, given each process's encoded ones (as an all-gather hands
/// them out), in island order: what IslandExchange::exchange returns.
std::vector<IslandReport> decodeGatheredReports(const std::vector<std::string>& byProcess);

}  // namespace sbcorla
