#pragma once
/// @file evidence_store.hpp
/// @brief What accommodation learned, kept in a repository file (table `online_evidence`,
/// beside the chunks), so that it survives a restart and is shared by every session that
/// uses the repository. Rows are keyed by schema name, robot type and robot id.

#include <filesystem>

#include "sbcorla/online/accommodation.hpp"

namespace sbcorla {

/// @brief Loads evidence from `file` into `into` (nothing when the file or the table does
/// not exist yet). Throws std::runtime_error for a file that is not a SQLite database.
void loadEvidence(const std::filesystem::path& file, Accommodation& into);

/// @brief Adds `delta` (evidence gathered since the last save) to the rows of `file`, in one
/// transaction, creating the file and the table when needed.
void saveEvidence(const std::filesystem::path& file, const std::map<Accommodation::Key, Evidence>& delta);

/// @brief Saves what `from` learned since the last save: the evidence per (schema, robot
/// type, robot) as saveEvidence does, then the chunks' trials and successes into their
/// usage figures (ChunkRepository::recordOutcomes, one transaction; the file is a chunk
/// repository, created or upgraded when needed).
void saveLearned(const std::filesystem::path& file, Accommodation& from);

}  // namespace sbcorla
