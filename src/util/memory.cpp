#include "sbcorla/util/memory.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace sbcorla {

namespace {
constexpr std::int64_t kRefreshNanoseconds = 5'000'000;  // a /proc read costs microseconds

std::uint64_t readResident() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long long size = 0, resident = 0;
  const int read = std::fscanf(f, "%llu %llu", &size, &resident);
  std::fclose(f);
  const long page = ::sysconf(_SC_PAGESIZE);
  return read == 2 && page > 0 ? resident * static_cast<std::uint64_t>(page) : 0;
}
}  // namespace

std::uint64_t physicalMemoryBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
}

std::uint64_t residentMemoryBytes() {
  static std::atomic<std::int64_t> readAt{0};
  static std::atomic<std::uint64_t> value{0};
  const std::int64_t now =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  std::int64_t last = readAt.load(std::memory_order_relaxed);
  if (now - last >= kRefreshNanoseconds && readAt.compare_exchange_strong(last, now)) value.store(readResident());
  return value.load(std::memory_order_relaxed);
}

void releaseFreedMemory() {
#if defined(__GLIBC__)
  ::malloc_trim(0);
#endif
}

void limitAllocatorArenas(int arenas) {
#if defined(__GLIBC__)
  ::mallopt(M_ARENA_MAX, arenas);
#else
  static_cast<void>(arenas);
#endif
}

std::uint64_t heapInUseBytes() {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const struct mallinfo2 m = ::mallinfo2();
  return m.uordblks + m.hblkhd;
#else
  return 0;
#endif
}

}  // namespace sbcorla
