// Application A, multi-robot transportation (dissertation ch. 5.1, Tables 3.1/3.2; see
// docs/applications.md). Every robot must produce motor control towards its goal (f5),
// which needs its own global position f1: by GPS, by laser on a map, or with help:
//  - a helper that knows its own f1 and sees the robot (camera or laser) computes the
//    robot's global position (ps3) and sends it (cs_other), received as the robot's own f1;
//  - a robot with a camera receives a teammate's own f1 (cs_own, arriving as f2 about that
//    teammate), watches it (ps5) and derives its own f1 from both (ps4).

#include <array>
#include <string>
#include <vector>

#include "generators.hpp"
#include "team_builder.hpp"

namespace sbcorla::detail {

namespace {

constexpr double kGpsChance = 0.5;
constexpr double kLaserChance = 0.6;
constexpr double kCameraChance = 0.8;
constexpr int kMaxHelp = 3;

struct Draw {
  bool gps = false, laser = false, camera = false;
  [[nodiscard]] bool localised() const { return gps || laser; }
  // Knows its own f1 alone and can measure another robot's relative position (f3).
  [[nodiscard]] bool helper() const { return laser || (gps && camera); }
};

// Sufficient condition for a complete solution: every robot without gps or laser can be
// served by a helper, each helper serving at most max_help of them (2 robots per goal).
bool feasible(const std::vector<Draw>& draws) {
  long needy = 0, helpers = 0;
  for (const auto& d : draws) {
    needy += d.localised() ? 0 : 1;
    helpers += d.helper() ? 1 : 0;
  }
  return needy <= kMaxHelp * helpers;
}

void addDefinitions(Team& team) {
  const std::array<SensorRow, 4> sensors{{{"gps", 2.0}, {"laser", 3.0}, {"camera", 2.0}, {"comm", 0.0}}};
  addSensors(team, sensors);
  const std::array<TypeRow, 5> types{{
      {"f1", Subject::Self, "own global position"},
      {"f2", Subject::Other, "another robot's global position"},
      {"f3", Subject::Other, "another robot's relative position"},
      {"f4", Subject::Self, "goal position"},
      {"f5", Subject::Self, "motor control towards the goal"},
  }};
  addTypes(team, types);
  using K = SchemaKind;
  const std::array<SchemaRow, 10> schemas{{
      {"ps1_gps", K::Perceptual, {"gps"}, {}, "f1", "", 1.0, 0.99},
      {"ps1_laser", K::Perceptual, {"laser"}, {}, "f1", "", 2.0, 0.97},
      {"ps2", K::Perceptual, {}, {}, "f4", "", 0.5, 1.0},
      {"ps3", K::Perceptual, {}, {"f1", "f3"}, "f2", "", 1.0, 0.99},
      {"ps4", K::Perceptual, {}, {"f2", "f3"}, "f1", "", 1.0, 0.99},
      {"ps5_camera", K::Perceptual, {"camera"}, {}, "f3", "", 1.0, 0.95},
      {"ps5_laser", K::Perceptual, {"laser"}, {}, "f3", "", 1.5, 0.9},
      {"ms_goto", K::Motor, {}, {"f1", "f4"}, "f5", "", 0.5, 0.99},
      {"cs_own", K::Communication, {"comm"}, {}, "f1", "f2", 0.5, 0.98},
      {"cs_other", K::Communication, {"comm"}, {}, "f2", "f1", 0.5, 0.98},
  }};
  addSchemas(team, schemas);
}

}  // namespace

Problem generateTransport(int robots, Rng& rng) {
  requireRobots(robots, 1, "A (transportation)");
  // Draws are repeated (from the same stream) until the team can be served completely.
  std::vector<Draw> draws(static_cast<std::size_t>(robots));
  do {
    for (auto& d : draws) {
      d.gps = rng.chance(kGpsChance);
      d.laser = rng.chance(kLaserChance);
      d.camera = rng.chance(kCameraChance);
    }
  } while (!feasible(draws));

  Team team;
  team.setName("A-transport-" + std::to_string(robots));
  addDefinitions(team);
  for (int i = 0; i < robots; ++i) {
    const Draw& d = draws[static_cast<std::size_t>(i)];
    std::vector<std::string> sensors{"comm"};
    if (d.gps) sensors.emplace_back("gps");
    if (d.laser) sensors.emplace_back("laser");
    if (d.camera) sensors.emplace_back("camera");
    addRobotWith(team, i + 1, sensors);
  }
  team.setLimits(TeamLimits{3, kMaxHelp});
  Task task = makeTask(team, "transport", {"f5"});
  return Problem{std::move(team), std::move(task)};
}

}  // namespace sbcorla::detail
