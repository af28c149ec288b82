#pragma once
// What every backend of the learned store (sqlite/, postgres/) does with its rows, whatever
// holds them: reading a stored body back (a row that cannot be read is a SkippedRow), the
// canonical texts the tables index (a role's needs, a template's outputs and shape), and
// the tests a look-up applies to what it read (a robot satisfying a role, a template
// serving a search). One definition, so that the backends cannot drift apart.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/store_types.hpp"

namespace sbcorla {

/// The chunk a row's body holds; nullopt, told of in `skipped`, for one that cannot be read
/// (not JSON, or a field missing or of the wrong type); none given: std::runtime_error naming
/// the row.
std::optional<FirstLevelChunk> chunkOfRow(std::int64_t id, std::string_view body, SkippedRows* skipped);

/// The template a row's body holds; as chunkOfRow.
std::optional<CoalitionTemplate> templateOfRow(std::int64_t id, std::string_view body, SkippedRows* skipped);

namespace store_rows {

/// Refuses (std::invalid_argument naming the chunk or row) an import's figures that
/// usageDefect refuses, or an evidence row without 0 <= successes <= trials.
void checkImport(const std::vector<ChunkWithUsage>& chunks, const std::vector<EvidenceRow>& evidence);

/// The canonical text of a role's needs in the signatures table: a JSON array of the sorted
/// distinct schema names (exact for any name, unlike the comma-joined capabilitySignature).
std::string needsText(const std::vector<std::string>& needs);
std::vector<std::string> needsFromText(const std::string& text);
/// needsText of each role of the chunk, in role order.
std::vector<std::string> roleSignatures(const FirstLevelChunk& chunk);

/// Each robot's schema names sorted and without repeats, each set once (in a set order).
std::vector<std::vector<std::string>> distinctSchemaSets(const std::vector<std::vector<std::string>>& robotSchemaSets);
/// Whether some robot's (sorted) schema names include every name of `needs` (sorted).
bool satisfiable(const std::vector<std::string>& needs, const std::vector<std::vector<std::string>>& robots);
/// Whether every role of the chunk is satisfiable by some robot.
bool playableBy(const FirstLevelChunk& chunk, const std::vector<std::vector<std::string>>& robots);

/// The distinct types the template's goals give, sorted, joined by ','.
std::string outputsText(const CoalitionTemplate& c);
/// The required types of a search, sorted, joined by ',' (what outputsText gives a template
/// that gives exactly these).
std::string requiredOutputsText(std::vector<std::string> required);
/// The fingerprint and the roles' texts (coalitionRolesText) sorted: templates of one shape
/// need the same robots and serve the same of them.
std::string shapeText(const CoalitionTemplate& c);
/// Whether a search takes a template (the cheapest of its shape) of these roles
/// (coalitionRolesText), whether every served role gets every type (`whole`), and this
/// fingerprint: every role playable by the team, then the definitions check.
bool servingAccepts(const CoalitionFilter& filter, std::string_view roles, bool whole, std::string_view fingerprint);

}  // namespace store_rows
}  // namespace sbcorla
