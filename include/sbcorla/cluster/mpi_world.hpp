#pragma once
/// @file mpi_world.hpp
/// @brief The processes one `mpirun` started, or this process alone. MPI is initialised only
/// when the process was started by an MPI launcher (OpenMPI's, MPICH's or a PMIx one), so
/// that every command run without `mpirun` starts as fast as before and needs no MPI runtime;
/// a build without MPI (SBCORLA_WITH_MPI=OFF) is always a world of one, and refuses to be
/// started as one of several ranks (each would do the whole work). Only the thread that
/// created the world may call its collective and point-to-point functions (MPI_THREAD_FUNNELED).
///
/// Messages are byte strings: what they hold (a run's index, a record's cells, migrants) is
/// encoded by the caller.

#include <optional>
#include <string>
#include <vector>

namespace sbcorla {

class MpiWorld {
 public:
  /// @brief A received message: its sender, its tag and its bytes.
  struct Message {
    int source = 0;
    int tag = 0;
    std::string bytes;
  };

  /// @brief Initialises MPI when launched by mpirun (finalised by the destructor); otherwise
  /// a world of one. std::runtime_error when started as one of several ranks by a build
  /// without MPI, or when MPI cannot be initialised.
  MpiWorld();
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  /// @brief Whether this build has MPI.
  static bool available();
  /// @brief How many ranks the launcher that started this process started (1 when none did),
  /// from its environment: known before MPI is initialised.
  static int launchedRanks();
  /// @brief This process's rank among them (0 when no launcher started it), from the same
  /// environment.
  static int launchedRank();

  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  /// @brief More than one rank.
  [[nodiscard]] bool distributed() const { return size_ > 1; }
  /// @brief Rank 0: the one that writes and prints.
  [[nodiscard]] bool leader() const { return rank_ == 0; }

  /// @brief Sends `bytes` to `rank` with `tag` (>= 0); returns when the buffer may be reused.
  void send(int rank, int tag, const std::string& bytes) const;
  /// @brief Waits for a message from any rank (or `source`) with any tag (or `tag`), sleeping
  /// between polls so that a waiting rank leaves its core to the others.
  [[nodiscard]] Message receive(std::optional<int> source = std::nullopt, std::optional<int> tag = std::nullopt) const;
  /// @brief A message that has arrived, without waiting; nullopt when none has.
  [[nodiscard]] std::optional<Message> poll(std::optional<int> source = std::nullopt,
                                            std::optional<int> tag = std::nullopt) const;
  /// @brief Every rank's bytes, in rank order, on every rank (collective).
  [[nodiscard]] std::vector<std::string> allGather(const std::string& mine) const;
  /// @brief The bytes of `root`, on every rank (collective).
  [[nodiscard]] std::string broadcast(const std::string& bytes, int root = 0) const;
  /// @brief Whether any rank passed true (collective).
  [[nodiscard]] bool anyTrue(bool mine) const;
  /// @brief Waits for every rank (collective).
  void barrier() const;

 private:
  int rank_ = 0;
  int size_ = 1;
  bool initialised_ = false;
};

}  // namespace sbcorla
