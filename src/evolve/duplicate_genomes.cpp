#include "duplicate_genomes.hpp"

#include <unordered_map>

namespace sbcorla::detail {

std::vector<EvaluationSource> findEvaluated(const std::vector<Genome>& current, const std::vector<Genome>& previous) {
  using Kind = EvaluationSource::Kind;
  // Hash -> individuals with that hash; genomes are compared in full, so a collision
  // costs a comparison, never a wrong copy.
  std::unordered_multimap<std::uint64_t, EvaluationSource> seen;
  seen.reserve(current.size() + previous.size());
  for (std::size_t k = 0; k < previous.size(); ++k)
    seen.emplace(previous[k].hash(), EvaluationSource{Kind::Previous, k});
  std::vector<EvaluationSource> out(current.size());
  for (std::size_t i = 0; i < current.size(); ++i) {
    const std::uint64_t h = current[i].hash();
    const auto [first, last] = seen.equal_range(h);
    const EvaluationSource* found = nullptr;
    for (auto it = first; it != last && !found; ++it) {
      const EvaluationSource& s = it->second;
      if ((s.kind == Kind::Current ? current[s.index] : previous[s.index]) == current[i]) found = &s;
    }
    if (found) {
      out[i] = *found;
    } else {
      seen.emplace(h, EvaluationSource{Kind::Current, i});
    }
  }
  return out;
}

}  // namespace sbcorla::detail
