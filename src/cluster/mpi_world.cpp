#include "sbcorla/cluster/mpi_world.hpp"

#include <chrono>
#include <climits>
#include <cstdlib>
#include <initializer_list>
#include <stdexcept>
#include <string_view>
#include <thread>

#include <fmt/format.h>

#ifdef SBCORLA_WITH_MPI
#include <mpi.h>
#endif

namespace sbcorla {

namespace {

/// The first of the variables that holds a number in [low, INT_MAX].
std::optional<int> numberFromEnvironment(std::initializer_list<const char*> names, long low) {
  for (const char* name : names) {
    const char* value = std::getenv(name);
    if (!value || !*value) continue;
    char* end = nullptr;
    const long n = std::strtol(value, &end, 10);
    if (*end == '\0' && n >= low && n <= INT_MAX) return static_cast<int>(n);
  }
  return std::nullopt;
}

/// A launcher's count of ranks, from the variable it sets in every process it starts.
std::optional<int> rankCountFromEnvironment() {
  if (auto n = numberFromEnvironment({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"}, 1)) return n;
  // A PMIx launcher that did not say how many: at least this one.
  if (std::getenv("PMIX_RANK")) return 1;
  return std::nullopt;
}

}  // namespace

int MpiWorld::launchedRanks() { return rankCountFromEnvironment().value_or(1); }

int MpiWorld::launchedRank() {
  return numberFromEnvironment({"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}, 0).value_or(0);
}

#ifdef SBCORLA_WITH_MPI

namespace {

int checkedCount(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::length_error(fmt::format("an MPI message of {} bytes is over MPI's limit of {}", n, INT_MAX));
  return static_cast<int>(n);
}

void check(int code, std::string_view what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(fmt::format("MPI: {} failed: {}", what, std::string_view(text, length)));
}

}  // namespace

bool MpiWorld::available() { return true; }

MpiWorld::MpiWorld() {
  if (!rankCountFromEnvironment()) return;  // not launched by mpirun: a world of one, MPI untouched
  int already = 0;
  MPI_Initialized(&already);
  if (already) throw std::logic_error("MPI is initialised already: one MpiWorld per process");
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  initialised_ = true;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiWorld::~MpiWorld() {
  if (!initialised_) return;
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

void MpiWorld::send(int rank, int tag, const std::string& bytes) const {
  check(MPI_Send(bytes.data(), checkedCount(bytes.size()), MPI_CHAR, rank, tag, MPI_COMM_WORLD), "MPI_Send");
}

std::optional<MpiWorld::Message> MpiWorld::poll(std::optional<int> source, std::optional<int> tag) const {
  if (!initialised_) return std::nullopt;
  int flag = 0;
  MPI_Status status;
  check(MPI_Iprobe(source.value_or(MPI_ANY_SOURCE), tag.value_or(MPI_ANY_TAG), MPI_COMM_WORLD, &flag, &status),
        "MPI_Iprobe");
  if (!flag) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  Message m{status.MPI_SOURCE, status.MPI_TAG, std::string(static_cast<std::size_t>(count), '\0')};
  check(MPI_Recv(m.bytes.data(), count, MPI_CHAR, m.source, m.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  return m;
}

MpiWorld::Message MpiWorld::receive(std::optional<int> source, std::optional<int> tag) const {
  if (!initialised_) throw std::logic_error("MpiWorld::receive in a world of one: no other rank can send");
  // MPI's own blocking receive spins on its core; a rank that waits for others sleeps instead.
  auto pause = std::chrono::microseconds(20);
  while (true) {
    if (auto m = poll(source, tag)) return std::move(*m);
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(1000));
  }
}

std::vector<std::string> MpiWorld::allGather(const std::string& mine) const {
  if (!initialised_) return {mine};
  int length = checkedCount(mine.size());
  std::vector<int> lengths(static_cast<std::size_t>(size_));
  check(MPI_Allgather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Allgather");
  std::vector<int> offsets(lengths.size());
  std::size_t total = 0;
  for (std::size_t r = 0; r < lengths.size(); ++r) {
    offsets[r] = checkedCount(total);
    total += static_cast<std::size_t>(lengths[r]);
  }
  std::string all(total, '\0');
  checkedCount(total);
  check(MPI_Allgatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
                       MPI_COMM_WORLD),
        "MPI_Allgatherv");
  std::vector<std::string> out;
  for (std::size_t r = 0; r < lengths.size(); ++r)
    out.push_back(all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(lengths[r])));
  return out;
}

std::string MpiWorld::broadcast(const std::string& bytes, int root) const {
  if (!initialised_) return bytes;
  int length = rank_ == root ? checkedCount(bytes.size()) : 0;
  check(MPI_Bcast(&length, 1, MPI_INT, root, MPI_COMM_WORLD), "MPI_Bcast");
  std::string out = rank_ == root ? bytes : std::string(static_cast<std::size_t>(length), '\0');
  check(MPI_Bcast(out.data(), length, MPI_CHAR, root, MPI_COMM_WORLD), "MPI_Bcast");
  return out;
}

bool MpiWorld::anyTrue(bool mine) const {
  if (!initialised_) return mine;
  int in = mine ? 1 : 0, out = 0;
  check(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD), "MPI_Allreduce");
  return out != 0;
}

void MpiWorld::barrier() const {
  if (initialised_) check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
}

#else  // built without MPI: a world of one

bool MpiWorld::available() { return false; }

MpiWorld::MpiWorld() {
  if (launchedRanks() > 1)
    throw std::runtime_error(fmt::format(
        "this sbcorla was built without MPI (SBCORLA_WITH_MPI=OFF): started as one of {} ranks, each would do the "
        "whole work; run it without mpirun, or build it with Debian's libopenmpi-dev",
        launchedRanks()));
}

MpiWorld::~MpiWorld() = default;

void MpiWorld::send(int, int, const std::string&) const {
  throw std::logic_error("MpiWorld::send in a world of one: there is no other rank");
}
std::optional<MpiWorld::Message> MpiWorld::poll(std::optional<int>, std::optional<int>) const { return std::nullopt; }
MpiWorld::Message MpiWorld::receive(std::optional<int>, std::optional<int>) const {
  throw std::logic_error("MpiWorld::receive in a world of one: no other rank can send");
}
std::vector<std::string> MpiWorld::allGather(const std::string& mine) const { return {mine}; }
std::string MpiWorld::broadcast(const std::string& bytes, int) const { return bytes; }
bool MpiWorld::anyTrue(bool mine) const { return mine; }
void MpiWorld::barrier() const {}

#endif

}  // namespace sbcorla
