// The indexed repository's lookup (ChunkRepository::relevantTo) against the full scan ECA
// used before schema version 3 (query per required output type, every body deserialised),
// on synthetic repositories of 10^3, 10^4 and 10^5 chunks and a 100-robot team.
// The synthetic repository and team are synthetic_chunks.hpp's. Files are built once per
// size in a temporary directory.

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "sbcorla/chunks/store_factory.hpp"
#include "synthetic_chunks.hpp"

namespace {

using namespace sbcorla;

using namespace sbcorla::bench;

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
