#pragma once
/// @file memory.hpp
/// @brief How much memory the machine has and this process holds, for memory budgets.

#include <cstdint>

namespace sbcorla {

/// @brief The machine's physical memory in bytes (0 where it cannot be read).
std::uint64_t physicalMemoryBytes();

/// @brief This process's resident memory in bytes, read at most every few milliseconds
/// (a cached value in between, so that searches may poll it often; thread-safe). 0 where
/// it cannot be read.
std::uint64_t residentMemoryBytes();

/// @brief Gives the memory freed since the last call back to the system where the
/// allocator keeps it (glibc), so that the resident size shows what is really in use.
void releaseFreedMemory();

}  // namespace sbcorla
