#include "sbcorla/cluster/mpi_island_exchange.hpp"

#include "sbcorla/evolve/island_codec.hpp"

namespace sbcorla {

std::vector<IslandReport> MpiIslandExchange::exchange(std::vector<IslandReport> mine) {
  return decodeGatheredReports(world_.allGather(encodeIslandReports(mine)));
}

}  // namespace sbcorla
