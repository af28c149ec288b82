// A learner process for the PostgreSQL tests (test_pg_learners.cpp): writes batches of
// chunks (support/learner_chunks.hpp) into one repository, each in one transaction, and
// prints "committed B" once batch B's transaction has committed.
//   pg_learner LOCATION overlap LEARNER BATCHES SIZE UNIVERSE
//   pg_learner LOCATION own FIRST BATCHES SIZE      (BATCHES 0: until killed)
// Exit 0 when every batch committed; 1, after "error: WHY", when one failed.

#include <cstdio>
#include <exception>
#include <string>

#include "sbcorla/chunks/store_factory.hpp"
#include "support/learner_chunks.hpp"

int main(int argc, char** argv) {
  using namespace sbcorla;
  if (argc < 6) {
    std::fprintf(stderr, "usage: pg_learner LOCATION overlap|own ...\n");
    return 2;
  }
  const std::string location = argv[1], mode = argv[2];
  try {
    const auto store = openStore(location);
    if (mode == "overlap" && argc == 7) {
      const int learner = std::stoi(argv[3]), batches = std::stoi(argv[4]), size = std::stoi(argv[5]),
                universe = std::stoi(argv[6]);
      for (int b = 0; b < batches; ++b) {
        store->storeChunks(test::overlappingBatch(learner, b, size, universe));
        std::printf("committed %d\n", b);
        std::fflush(stdout);
      }
    } else if (mode == "own") {
      const int first = std::stoi(argv[3]), batches = std::stoi(argv[4]), size = std::stoi(argv[5]);
      for (int b = first; batches == 0 || b < first + batches; ++b) {
        store->storeChunks(test::ownBatch(b, size));
        std::printf("committed %d\n", b);
        std::fflush(stdout);
      }
    } else {
      std::fprintf(stderr, "pg_learner: bad arguments\n");
      return 2;
    }
  } catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    std::fflush(stdout);
    return 1;
  }
  return 0;
}
