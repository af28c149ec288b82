// The indexed repository's lookup (ChunkRepository::relevantTo) against the full scan ECA
// used before schema version 3 (query per required output type, every body deserialised),
// on synthetic repositories of 10^3, 10^4 and 10^5 chunks and a 100-robot team.
//
// The synthetic repository imitates many applications: 100 applications, each with its own
// 12 schema names and 4 robot types (6-9 of its schemas each); output types are shared (20
// in all, as "position" is). A chunk belongs to one application: 1-3 roles, each running 1-4
// schemas of one of its robot types, some roles of another application's type (so that
// matching must look at every role). The team: 100 robots of application 0's 4 types, which
// require 3 output types. Files are built once per size in a temporary directory.

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "sbcorla/chunks/store_factory.hpp"

namespace {

using namespace sbcorla;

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

struct Files {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("sbcorla_bench_repository_" + std::to_string(::getpid()));
  std::map<std::int64_t, std::filesystem::path> bySize;
  ~Files() { std::filesystem::remove_all(dir); }
  const std::filesystem::path& of(std::int64_t size) {
    auto it = bySize.find(size);
    if (it != bySize.end()) return it->second;
    std::filesystem::create_directories(dir);
    const auto file = dir / ("scs" + std::to_string(size) + ".db");
    World world;
    const auto repo = openStore(file);
    constexpr int kBatch = 10000;
    for (std::int64_t done = 0; done < size;) {
      std::vector<FirstLevelChunk> batch;
      for (; done < size && static_cast<int>(batch.size()) < kBatch; ++done)
        batch.push_back(world.chunk(static_cast<int>(done)));
      repo->storeChunks(batch);
    }
    return bySize.emplace(size, file).first->second;
  }
};

Files& files() {
  static Files f;
  return f;
}

const std::vector<std::string> kRequired{"f0", "f1", "f2"};

std::vector<std::vector<std::string>> teamSchemaSets() {
  const World world;  // the same applications as the repository's
  std::vector<std::vector<std::string>> robots;
  for (int r = 0; r < 100; ++r) robots.push_back(world.types[0][static_cast<std::size_t>(r % kTypesPerApp)]);
  return robots;
}

void BM_RelevantTo(benchmark::State& state) {
  const auto repo = openStore(files().of(state.range(0)), StoreAccess::ReadOnly);
  const auto robots = teamSchemaSets();
  std::size_t found = 0;
  for (auto _ : state) {
    const auto chunks = repo->relevantTo(kRequired, robots);
    found = chunks.size();
    benchmark::DoNotOptimize(chunks.data());
  }
  state.counters["chunks"] = static_cast<double>(state.range(0));
  state.counters["returned"] = static_cast<double>(found);
}

void BM_FullScanQuery(benchmark::State& state) {
  const auto repo = openStore(files().of(state.range(0)), StoreAccess::ReadOnly);
  std::size_t found = 0;
  for (auto _ : state) {
    std::vector<FirstLevelChunk> chunks;
    for (const auto& t : kRequired) {
      auto some = repo->query(t);
      std::move(some.begin(), some.end(), std::back_inserter(chunks));
    }
    found = chunks.size();
    benchmark::DoNotOptimize(chunks.data());
  }
  state.counters["chunks"] = static_cast<double>(state.range(0));
  state.counters["returned"] = static_cast<double>(found);
}

BENCHMARK(BM_RelevantTo)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullScanQuery)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
