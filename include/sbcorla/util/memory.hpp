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

/// @brief Caps the allocator's arenas (glibc; nothing elsewhere). Each thread that allocates
/// may otherwise get an arena of its own, which keeps what it freed: a long-running process
/// whose work comes and goes on many threads (a server's jobs) grows with them. Call it
/// before the threads start.
void limitAllocatorArenas(int arenas);

/// @brief Bytes the allocator has handed out and not had back (glibc; 0 elsewhere): what the
/// process really uses of its heap, against which its resident size shows what it keeps.
std::uint64_t heapInUseBytes();

}  // namespace sbcorla
