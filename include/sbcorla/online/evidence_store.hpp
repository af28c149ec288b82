#pragma once
/// @file evidence_store.hpp
/// @brief What accommodation learned, kept in a learned store (learned_store.hpp: its
/// evidence rows, beside the chunks), so that it survives a restart and is shared by every
/// session that uses the store. Rows are keyed by schema name, robot type and robot id.

#include <map>

#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/online/accommodation.hpp"

namespace sbcorla {

/// @brief Loads the store's evidence into `into` (nothing when it has none yet).
void loadEvidence(const LearnedStore& store, Accommodation& into);

/// @brief Adds `delta` (evidence gathered since the last save) to the store's rows, in one
/// transaction.
void saveEvidence(LearnedStore& store, const std::map<Accommodation::Key, Evidence>& delta);

/// @brief Saves what `from` learned since the last save: the evidence per (schema, robot
/// type, robot) as saveEvidence does, then the chunks' trials and successes into their
/// usage figures (LearnedStore::recordOutcomes, one transaction).
void saveLearned(LearnedStore& store, Accommodation& from);

}  // namespace sbcorla
