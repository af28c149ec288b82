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

namespace {

const char* kTeam = R"(
sensors: {gps: {cost: 2.0}, laser: {cost: 3.0}, camera: {cost: 2.0}, comm: {}}
info_types:
  f1: {about: self}
  f2: {about: other}
  f3: {about: other}
  f4: {about: self}
schemas:
  - {name: ps1_gps,   kind: perceptual, sensors: [gps],    inputs: [],       output: f1, cost: 1.0, success: 0.99}
  - {name: ps1_laser, kind: perceptual, sensors: [laser],  inputs: [],       output: f1, cost: 1.5, success: 0.97}
  - {name: ps3,       kind: perceptual,                    inputs: [f1, f3], output: f2, cost: 1.0, success: 0.99}
  - {name: ps4,       kind: perceptual,                    inputs: [f2, f3], output: f1, cost: 1.0, success: 0.99}
  - {name: ps5,       kind: perceptual, sensors: [camera], inputs: [],       output: f3, cost: 1.0, success: 0.95}
  - {name: cs_own,    kind: communication, sensors: [comm], send: f1, receive: f2, cost: 0.5, success: 0.98}
  - {name: cs_other,  kind: communication, sensors: [comm], send: f2, receive: f1, cost: 0.5, success: 0.98}
robots:
  - {id: r1, sensors: [comm]}
  - {id: r2, sensors: [comm]}
  - {id: r3, sensors: [gps, comm]}
  - {id: r5, sensors: [laser, camera, comm], type: "4"}
limits: {max_subteam: 3, max_help: 3}
)";

const sbcorla::Problem& problem() {
  static const sbcorla::Problem p = [] {
    auto parsed = sbcorla::parseTeamText(kTeam, "team.yaml");
    auto task = sbcorla::parseTaskText("requires: [f1]\n", "task.yaml", parsed.team);
    return sbcorla::Problem{std::move(parsed.team), std::move(task)};
  }();
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sbcorla::SolutionDocument doc;
  try {
    doc = sbcorla::parseSolutionText(text, "fuzz.json");
  } catch (const sbcorla::InputError&) {
    return 0;
  }
  const auto& p = problem();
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
