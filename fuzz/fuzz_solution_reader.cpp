// Fuzz target: the solution reader and the validator, against the spec's example team.
// Any input must parse or raise InputError; what parses is resolved and validated without
// crashing; a valid solution written back must read back valid with the same figures.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/solution_figures.hpp"
#include "spec_problem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sbcorla::SolutionDocument doc;
  try {
    doc = sbcorla::parseSolutionText(text, "fuzz.json");
  } catch (const sbcorla::InputError&) {
    return 0;
  }
  const auto& p = sbcorla::fuzz::specProblem();
  const auto report = sbcorla::checkSolution(p, doc);
  if (!report.valid()) return 0;
  const auto resolved = sbcorla::resolveSolution(p, doc);
  // Written as judged: with the estimates the file records (judged_with), if any.
  sbcorla::Problem judged = p;
  std::vector<sbcorla::Violation> unresolved;
  if (auto estimates = sbcorla::recordedEstimates(p, doc, unresolved)) judged.estimates = std::move(*estimates);
  const std::string written = sbcorla::solutionToJson(judged, resolved.solution, "fuzz").dump();
  const auto again = sbcorla::checkSolution(p, sbcorla::parseSolutionText(written, "roundtrip.json"));
  if (!again.valid() || sbcorla::compareSolutions(again.figures, report.figures) != 0) {
    std::fprintf(stderr, "valid solution did not round trip:\n%s\n", written.c_str());
    std::abort();
  }
  return 0;
}
