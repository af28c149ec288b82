// Application B, box pushing (dissertation ch. 5.1; see docs/applications.md). Every robot
// must produce motor control for the push direction (push), motor control for alignment
// with the box (align), and know the status of a teammate (mate_status: whether it has
// just pushed), which only comes by communication. Laser measures the box's relative
// position or confirms contact; the camera sees the goal (a coloured blob) and computes
// the push direction; sonar detects the box. A robot that lacks the box sensors or the
// camera is helped: a teammate that sees it computes the box position or the push
// direction relative to it and sends them (cs_box, cs_dir).

#include <array>
#include <string>
#include <vector>

#include "generators.hpp"
#include "team_builder.hpp"

namespace sbcorla::detail {

namespace {

constexpr double kLaserChance = 0.7;
constexpr double kCameraChance = 0.75;
constexpr double kSonarChance = 0.75;

struct Draw {
  bool laser = false, camera = false, sonar = false;
  // Pushes without help: sees the box (laser or sonar) and the goal (camera).
  [[nodiscard]] bool selfSufficient() const { return camera && (laser || sonar); }
};

// Sufficient condition for a complete solution with max_help 3: at least two
// self-sufficient robots (they tell each other their status), and at most two other
// robots for each of them to serve (box position, push direction and status all come from
// one helper, so every goal draws on at most 2 robots).
bool feasible(const std::vector<Draw>& draws) {
  long self = 0;
  for (const auto& d : draws) self += d.selfSufficient() ? 1 : 0;
  const long others = static_cast<long>(draws.size()) - self;
  return self >= 2 && others <= 2 * self;
}

void addDefinitions(Team& team) {
  const std::array<SensorRow, 4> sensors{{{"laser", 3.0}, {"camera", 2.0}, {"sonar", 1.0}, {"comm", 0.0}}};
  addSensors(team, sensors);
  const std::array<TypeRow, 11> types{{
      {"box_rel", Subject::Self, "position of the box relative to me"},
      {"goal_rel", Subject::Self, "goal location (coloured blob) relative to me"},
      {"goal_dir", Subject::Self, "my push direction towards the goal"},
      {"contact", Subject::Self, "confirmed contact with the box"},
      {"status", Subject::Self, "my status: I have just pushed"},
      {"mate_rel", Subject::Other, "a teammate's position relative to me"},
      {"mate_box_rel", Subject::Other, "position of the box relative to a teammate"},
      {"mate_goal_dir", Subject::Other, "a teammate's push direction"},
      {"mate_status", Subject::Other, "a teammate's status: it has just pushed"},
      {"push", Subject::Self, "motor control for the push direction"},
      {"align", Subject::Self, "motor control for alignment with the box"},
  }};
  addTypes(team, types);
  using K = SchemaKind;
  const std::array<SchemaRow, 19> schemas{{
      {"ps_box_laser", K::Perceptual, {"laser"}, {}, "box_rel", "", 1.0, 0.98},
      {"ps_contact_laser", K::Perceptual, {"laser"}, {"box_rel"}, "contact", "", 0.5, 0.98},
      {"ps_mate_laser", K::Perceptual, {"laser"}, {}, "mate_rel", "", 1.0, 0.95},
      {"ps_goal_camera", K::Perceptual, {"camera"}, {}, "goal_rel", "", 1.0, 0.95},
      {"ps_dir_camera", K::Perceptual, {"camera"}, {"goal_rel", "box_rel"}, "goal_dir", "", 1.0, 0.97},
      {"ps_mate_camera", K::Perceptual, {"camera"}, {}, "mate_rel", "", 1.0, 0.93},
      {"ps_box_sonar", K::Perceptual, {"sonar"}, {}, "box_rel", "", 1.0, 0.9},
      {"ps_contact_sonar", K::Perceptual, {"sonar"}, {"box_rel"}, "contact", "", 0.5, 0.9},
      {"ps_mate_sonar", K::Perceptual, {"sonar"}, {}, "mate_rel", "", 1.5, 0.85},
      {"ps_status", K::Perceptual, {}, {"push"}, "status", "", 0.5, 0.99},
      {"ps_status_contact", K::Perceptual, {}, {"contact"}, "status", "", 0.3, 0.99},
      {"ps_mate_box", K::Perceptual, {}, {"box_rel", "mate_rel"}, "mate_box_rel", "", 1.0, 0.97},
      {"ps_mate_dir", K::Perceptual, {}, {"goal_dir", "mate_rel"}, "mate_goal_dir", "", 1.0, 0.97},
      {"ms_push", K::Motor, {}, {"goal_dir", "box_rel"}, "push", "", 0.5, 0.99},
      {"ms_align", K::Motor, {}, {"box_rel"}, "align", "", 1.0, 0.95},
      {"ms_align_contact", K::Motor, {}, {"box_rel", "contact"}, "align", "", 0.5, 0.99},
      {"cs_status", K::Communication, {"comm"}, {}, "status", "mate_status", 0.5, 0.98},
      {"cs_box", K::Communication, {"comm"}, {}, "mate_box_rel", "box_rel", 0.5, 0.98},
      {"cs_dir", K::Communication, {"comm"}, {}, "mate_goal_dir", "goal_dir", 0.5, 0.98},
  }};
  addSchemas(team, schemas);
}

}  // namespace

Problem generateBoxPushing(int robots, Rng& rng) {
  requireRobots(robots, 2, "B (box pushing: every robot needs a teammate's status)");
  std::vector<Draw> draws(static_cast<std::size_t>(robots));
  do {  // repeated (same stream) until the team can be served completely
    for (auto& d : draws) {
      d.laser = rng.chance(kLaserChance);
      d.camera = rng.chance(kCameraChance);
      d.sonar = rng.chance(kSonarChance);
    }
  } while (!feasible(draws));

  Team team;
  team.setName("B-box-pushing-" + std::to_string(robots));
  addDefinitions(team);
  for (int i = 0; i < robots; ++i) {
    const Draw& d = draws[static_cast<std::size_t>(i)];
    std::vector<std::string> sensors{"comm"};
    if (d.laser) sensors.emplace_back("laser");
    if (d.camera) sensors.emplace_back("camera");
    if (d.sonar) sensors.emplace_back("sonar");
    addRobotWith(team, i + 1, sensors);
  }
  team.setLimits(TeamLimits{3, 3});
  Task task = makeTask(team, "push-box", {"push", "align", "mate_status"});
  return Problem{std::move(team), std::move(task)};
}

}  // namespace sbcorla::detail
