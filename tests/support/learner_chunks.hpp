#pragma once
// The chunks the learner processes of the PostgreSQL tests write (tests/pg_learner.cpp), made
// the same way by the tests that check what they stored.

#include <string>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"

namespace sbcorla::test {

/// A small valid chunk for f1 (a receiver running `a`, a helper `b`) that `tag` tells from
/// every other.
inline FirstLevelChunk taggedChunk(const std::string& tag) {
  FirstLevelChunk c;
  c.outputType = "f1";
  c.robotTypes = {"t" + tag, "t1"};
  c.nodes.push_back({"a", Role::None, 0, kChunkNoRole});
  c.nodes.push_back({"b", Role::None, 1, kChunkNoRole});
  c.edges.push_back({0, kChunkOutput, "f1"});
  c.edges.push_back({1, 0, "x"});
  c.cost = 3;
  c.fingerprint = "fp";
  return c;
}

/// Overlapping learners: batch `b` of learner `l` holds `size` chunks of a universe of
/// `universe` tags, starting at a place of its own, so that the learners' sets overlap.
inline std::vector<FirstLevelChunk> overlappingBatch(int l, int b, int size, int universe) {
  std::vector<FirstLevelChunk> out;
  for (int j = 0; j < size; ++j) out.push_back(taggedChunk("u" + std::to_string((l * 37 + b * size + j) % universe)));
  return out;
}

/// Batches of their own: batch `b` holds `size` chunks no other batch has.
inline std::vector<FirstLevelChunk> ownBatch(int b, int size) {
  std::vector<FirstLevelChunk> out;
  for (int j = 0; j < size; ++j) out.push_back(taggedChunk("b" + std::to_string(b) + "_" + std::to_string(j)));
  return out;
}

}  // namespace sbcorla::test
