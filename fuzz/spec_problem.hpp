#pragma once
// The specification's example team and task (docs/model.md), which the fuzz targets read
// their inputs against.

#include <utility>

#include "sbcorla/io/problem_reader.hpp"

namespace sbcorla::fuzz {

inline constexpr const char* kSpecTeam = R"(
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

inline const Problem& specProblem() {
  static const Problem p = [] {
    auto parsed = parseTeamText(kSpecTeam, "team.yaml");
    auto task = parseTaskText("requires: [f1]\n", "task.yaml", parsed.team);
    return Problem{std::move(parsed.team), std::move(task)};
  }();
  return p;
}

}  // namespace sbcorla::fuzz
