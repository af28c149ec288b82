#pragma once
/// @file mpi_island_exchange.hpp
/// @brief EL's islands over the ranks of one mpirun: island i lives on rank i mod size, and
/// at every synchronisation point each rank's island reports go to every rank (one
/// all-gather of their bytes, island_codec.hpp). Every rank then decides, migrates and ends
/// alike; rank 0 writes.

#include "sbcorla/cluster/mpi_world.hpp"
#include "sbcorla/evolve/island_exchange.hpp"

namespace sbcorla {

/// @brief An IslandExchange over `world`, which must outlive it. Called from the thread that
/// created the world (MPI_THREAD_FUNNELED): EL exchanges on the thread that called solve().
class MpiIslandExchange final : public IslandExchange {
 public:
  explicit MpiIslandExchange(const MpiWorld& world) : world_(world) {}
  [[nodiscard]] int processes() const override { return world_.size(); }
  [[nodiscard]] int process() const override { return world_.rank(); }
  std::vector<IslandReport> exchange(std::vector<IslandReport> mine) override;

 private:
  const MpiWorld& world_;
};

}  // namespace sbcorla
