#include "sbcorla/online/evidence_store.hpp"

#include <cstdint>
#include <vector>

namespace sbcorla {

void loadEvidence(const LearnedStore& store, Accommodation& into) {
  for (const EvidenceRow& row : store.evidence())
    into.add({row.schema, row.robotType, row.robot},
             {static_cast<std::uint64_t>(row.trials), static_cast<std::uint64_t>(row.successes)});
}

void saveEvidence(LearnedStore& store, const std::map<Accommodation::Key, Evidence>& delta) {
  std::vector<EvidenceRow> rows;
  for (const auto& [key, e] : delta)
    rows.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), static_cast<std::int64_t>(e.trials),
                    static_cast<std::int64_t>(e.successes)});
  store.addEvidence(rows);
}

void saveLearned(LearnedStore& store, Accommodation& from) {
  saveEvidence(store, from.takeNew());
  const std::vector<ChunkOutcomes> chunks = from.takeNewChunks();
  if (!chunks.empty()) store.recordOutcomes(chunks);
}

}  // namespace sbcorla
