// The learned store's backends side by side (docs/postgresql.md has the table): SQLite (a
// file in a temporary directory) against PostgreSQL (SBCORLA_BENCH_POSTGRES, a location; else
// a server of its own, tests/support/pg_server.sh), on the synthetic repository of
// synthetic_chunks.hpp at 10^3, 10^4 and 10^5 stored chunks:
// - inserts/s of new chunks, batches of 250, by 1 writer and by 8 writers at once (threads,
//   each with a store of its own: a connection of its own, as processes would have);
// - the look-up of the chunks relevant to a 100-robot team (relevantTo), median of 7.
//   bench_store_backends [--sizes 1000,10000,100000] [--backends sqlite,postgresql]

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <fmt/format.h>

#include "sbcorla/chunks/store_factory.hpp"
#include "synthetic_chunks.hpp"

namespace {

using namespace sbcorla;
using Clock = std::chrono::steady_clock;

constexpr int kBatch = 250, kWriters = 8, kBatchesPerWriter = 4;

double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

std::vector<std::vector<FirstLevelChunk>> batches(bench::World& world, int& serial, int count) {
  std::vector<std::vector<FirstLevelChunk>> out(static_cast<std::size_t>(count));
  for (auto& b : out)
    for (int i = 0; i < kBatch; ++i) b.push_back(world.chunk(serial++));
  return out;
}

/// Inserts/s of `writers` stores on `location` writing their batches at once.
double insertRate(const std::string& location, const std::vector<std::vector<std::vector<FirstLevelChunk>>>& work) {
  std::vector<std::shared_ptr<LearnedStore>> stores;
  StoreOptions options;
  options.lockTimeoutSeconds = 60;  // SQLite's writers queue for the file's lock
  for (std::size_t w = 0; w < work.size(); ++w) stores.push_back(openStore(location, StoreAccess::ReadWrite, options));
  std::size_t chunks = 0;
  for (const auto& w : work)
    for (const auto& b : w) chunks += b.size();
  const auto start = Clock::now();
  {
    std::vector<std::jthread> threads;
    for (std::size_t w = 0; w < work.size(); ++w)
      threads.emplace_back([&, w] {
        for (const auto& b : work[w]) stores[w]->storeChunks(b);
      });
  }
  return static_cast<double>(chunks) / seconds(start);
}

struct Row {
  std::string backend;
  int size = 0;
  double fill = 0, one = 0, eight = 0, lookupMs = 0;
  std::size_t returned = 0;
};

Row measure(const std::string& backend, const std::string& location, int size) {
  Row row{backend, size};
  bench::World world;
  int serial = 0;
  {  // the repository of `size` chunks, by one writer in batches of 1000 (its rate: "fill")
    const auto store = openStore(location);
    const auto start = Clock::now();
    for (int done = 0; done < size;) {
      std::vector<FirstLevelChunk> b;
      for (; done < size && b.size() < 1000; ++done) b.push_back(world.chunk(serial++));
      store->storeChunks(b);
    }
    row.fill = size / seconds(start);
  }
  row.one = insertRate(location, {batches(world, serial, kBatchesPerWriter * 2)});
  std::vector<std::vector<std::vector<FirstLevelChunk>>> eight;
  for (int w = 0; w < kWriters; ++w) eight.push_back(batches(world, serial, kBatchesPerWriter));
  row.eight = insertRate(location, eight);
  const auto store = openStore(location, StoreAccess::ReadOnly);
  const auto robots = bench::teamSchemaSets();
  std::vector<double> times;
  for (int i = 0; i < 7; ++i) {
    const auto start = Clock::now();
    row.returned = store->relevantTo(bench::kRequired, robots).size();
    times.push_back(seconds(start) * 1000);
  }
  std::sort(times.begin(), times.end());
  row.lookupMs = times[times.size() / 2];
  return row;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find(',', at), text.size());
    out.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

std::string firstLine(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sizes{"1000", "10000", "100000"}, backends{"sqlite", "postgresql"};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--sizes") sizes = split(argv[i + 1]);
    if (flag == "--backends") backends = split(argv[i + 1]);
  }
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("sbcorla-bench-stores-{}", ::getpid());
  std::filesystem::create_directories(dir);
  const std::string script = std::string(SBCORLA_SOURCE_DIR) + "/tests/support/pg_server.sh";
  std::string pg;
  bool ownServer = false;
  if (std::find(backends.begin(), backends.end(), "postgresql") != backends.end()) {
    if (const char* given = std::getenv("SBCORLA_BENCH_POSTGRES"); given && *given) {
      pg = given;
    } else if (std::system(fmt::format("bash '{}' start '{}/pg' >/dev/null", script, dir.string()).c_str()) == 0 &&
               std::filesystem::exists(dir / "pg" / "location")) {
      pg = firstLine(dir / "pg" / "location");
      ownServer = true;
    } else {
      fmt::print(stderr, "no PostgreSQL server: PostgreSQL left out\n");
    }
  }
  fmt::print(
      "| backend | stored chunks | fill, 1 writer (chunks/s) | inserts/s, 1 writer | inserts/s, 8 writers | "
      "relevantTo, 100 robots (ms) | chunks returned |\n|---|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& size : sizes)
    for (const std::string& backend : backends) {
      std::string location;
      const std::string name = fmt::format("bench_{}_{}", size, ::getpid());
      if (backend == "sqlite")
        location = "sqlite:" + (dir / (name + ".db")).string();
      else if (!pg.empty())
        location = pg + (pg.find('?') == std::string::npos ? "?" : "&") + "schema=" + name;
      else
        continue;
      const Row r = measure(backend, location, std::stoi(size));
      fmt::print("| {} | {} | {:.0f} | {:.0f} | {:.0f} | {:.2f} | {} |\n", r.backend, r.size, r.fill, r.one, r.eight,
                 r.lookupMs, r.returned);
      std::fflush(stdout);
    }
  if (ownServer) (void)std::system(fmt::format("bash '{}' stop '{}/pg' >/dev/null 2>&1", script, dir.string()).c_str());
  std::filesystem::remove_all(dir);
  return 0;
}
