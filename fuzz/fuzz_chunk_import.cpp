// Fuzz target: `chunks import`'s reader, both formats (JSON and the text of Figure 4.2), and
// what a search does with what it accepts. Any input must be refused with InputError or
// give chunks that pass chunkDefect; what is accepted must write back, in either format, as
// the same chunks, and ECA on the spec's example team must give a valid solution with them
// (a cyclic chunk accepted by import once crashed every chunk search).

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/chunks/eca.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/service/chunk_exchange.hpp"
#include "spec_problem.hpp"

namespace {

using sbcorla::service::ChunkExchange;

[[noreturn]] void fail(const std::string& why, const std::string& text) {
  std::fprintf(stderr, "%s\n%s\n", why.c_str(), text.c_str());
  std::abort();
}

std::vector<std::string> keys(const ChunkExchange& x) {
  std::vector<std::string> out;
  for (const auto& c : x.chunks) out.push_back(c.key());
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ChunkExchange x;
  try {
    x = sbcorla::service::parseChunkExchange(text, "fuzz");
  } catch (const sbcorla::InputError&) {
    return 0;
  }
  for (const auto& c : x.chunks)
    if (auto defect = sbcorla::chunkDefect(c))
      fail("import accepted a chunk harvesting could not make: " + *defect, text);

  std::vector<sbcorla::StoredChunk> stored;
  for (const auto& c : x.chunks) stored.push_back({static_cast<std::int64_t>(stored.size() + 1), c, {}});
  for (const bool json : {true, false}) {
    const std::string written = json ? sbcorla::service::chunkExchangeJson(stored, x.coalitions)
                                     : sbcorla::service::chunkExchangeText(stored, x.coalitions);
    ChunkExchange again;
    try {
      again = sbcorla::service::parseChunkExchange(written, "written");
    } catch (const sbcorla::InputError& e) {
      fail(std::string("what import accepted does not read back: ") + e.what(), written);
    }
    if (keys(again) != keys(x) || again.coalitions.size() != x.coalitions.size())
      fail("what import accepted reads back as other chunks", written);
  }

  const auto& problem = sbcorla::fuzz::specProblem();
  sbcorla::EcaParams params;
  params.trials = 24;  // the example's 4 robots: every ordering
  sbcorla::ChunkSearchSolver eca(params, false, x.chunks);
  sbcorla::Termination t;
  t.timeLimit(2);
  const auto result = eca.solve(problem, t);
  if (!sbcorla::validate(problem, result.solution).valid())
    fail("ECA with the imported chunks gave an invalid solution", text);
  return 0;
}
