#pragma once
/// @file chunk_assembler.hpp
/// @brief Algorithm 5, step 3: gives a robot a second-level chunk by binding the chunks'
/// helper roles to real robots of the right types and instantiating their schemas into a
/// team solution, reusing instances that already exist, with MTH and MSS respected.

#include <cstdint>
#include <memory>
#include <vector>

#include "sbcorla/chunks/chunk_library.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla {

/// @brief Builds one team solution robot by robot. Every successful assign() leaves a
/// valid solution (spec section 3); a failed one leaves it unchanged.
class ChunkAssembler {
 public:
  ChunkAssembler(const Problem& problem, const ChunkLibrary& library);
  ~ChunkAssembler();
  ChunkAssembler(const ChunkAssembler&) = delete;
  ChunkAssembler& operator=(const ChunkAssembler&) = delete;

  /// @brief Back to the empty solution.
  void reset();
  /// @brief Gives `robot` (which must not be assigned yet) every required type through
  /// `chunk`'s parts. Helper roles are bound to robots of their types; of up to
  /// `maxBindings` bindings tried per part (helpers this robot already uses first, then
  /// robots already in the solution, then the rest, each by fewest robots helped), the one
  /// adding the least cost wins. Returns false when none fits.
  bool assign(RobotId robot, const SecondLevelChunk& chunk, std::size_t maxBindings = 32);
  [[nodiscard]] const TeamSolution& solution() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sbcorla
