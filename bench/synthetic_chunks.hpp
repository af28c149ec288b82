#pragma once
// The synthetic repository of the repository benchmarks (bench_repository.cpp,
// bench_store_backends.cpp): it imitates many applications. 100 applications, each with its
// own 12 schema names and 4 robot types (6-9 of its schemas each); output types are shared
// (20 in all, as "position" is). A chunk belongs to one application: 1-3 roles, each running
// 1-4 schemas of one of its robot types, some roles of another application's type (so that
// matching must look at every role). The team: 100 robots of application 0's 4 types, which
// require 3 output types.

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"

namespace sbcorla::bench {

constexpr int kApplications = 100, kSchemasPerApp = 12, kTypesPerApp = 4, kOutputs = 20;

struct World {
  std::vector<std::vector<std::vector<std::string>>> types;  // [app][type] schema names
  std::mt19937_64 rng{20261217};
  std::uint64_t draw(std::uint64_t n) { return rng() % n; }
  World() {
    for (int a = 0; a < kApplications; ++a) {
      types.emplace_back();
      for (int t = 0; t < kTypesPerApp; ++t) {
        std::vector<std::string> names;
        for (int s = 0; s < kSchemasPerApp; ++s) names.push_back("a" + std::to_string(a) + "_s" + std::to_string(s));
        std::shuffle(names.begin(), names.end(), rng);
        names.resize(6 + draw(4));
        std::sort(names.begin(), names.end());
        types.back().push_back(std::move(names));
      }
    }
  }
  FirstLevelChunk chunk(int serial) {
    FirstLevelChunk c;
    const auto app = draw(kApplications);
    c.outputType = "f" + std::to_string(draw(kOutputs));
    const auto roles = 1 + draw(3);
    for (std::uint64_t role = 0; role < roles; ++role) {
      const auto a = draw(10) == 0 ? draw(kApplications) : app;
      auto names = types[a][draw(kTypesPerApp)];
      std::shuffle(names.begin(), names.end(), rng);
      names.resize(1 + draw(4));
      c.robotTypes.push_back("a" + std::to_string(a) + "_t" + std::to_string(serial % 7));
      for (const auto& n : names) c.nodes.push_back({n, Role::None, static_cast<ChunkRole>(role), kChunkNoRole});
    }
    c.edges.push_back({0, kChunkOutput, c.outputType});
    for (std::size_t i = 1; i < c.nodes.size(); ++i) c.edges.push_back({static_cast<std::uint16_t>(i), 0, "x"});
    c.cost = 1 + static_cast<double>(draw(1000)) / 10;
    c.fingerprint = "fp" + std::to_string(serial);  // every chunk distinct
    return c;
  }
};

inline const std::vector<std::string> kRequired{"f0", "f1", "f2"};

inline std::vector<std::vector<std::string>> teamSchemaSets() {
  const World world;  // the same applications as the repository's
  std::vector<std::vector<std::string>> robots;
  for (int r = 0; r < 100; ++r) robots.push_back(world.types[0][static_cast<std::size_t>(r % kTypesPerApp)]);
  return robots;
}

}  // namespace sbcorla::bench
