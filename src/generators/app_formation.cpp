// Application C, robot formation (dissertation ch. 5.1; see docs/applications.md). Every
// robot must obtain its formation set-point. Robot r1 leads and computes it from its own
// position alone. Robot ri (i >= 2) computes it from its own position and the position of
// r(i-1), the robot ahead, which only r(i-1) can provide: the only schema that uses it
// (ms_follow_ri) needs ri's abstract sensor follow_ri, the only way to obtain it is the
// channel cs_r(i-1)_ri, and that channel needs the abstract sensor link_r(i-1)_ri, held by
// r(i-1) and ri alone. The position sent is computed locally (odometry, or by the optional
// gps or camera), so each goal draws on two robots.

#include <array>
#include <string>
#include <vector>

#include "generators.hpp"
#include "team_builder.hpp"

namespace sbcorla::detail {

namespace {

constexpr double kGpsChance = 0.5;
constexpr double kCameraChance = 0.5;

std::string linkName(int i) { return "link_" + robotName(i) + "_" + robotName(i + 1); }
std::string aheadType(int i) { return "pos_of_" + robotName(i); }

}  // namespace

Problem generateFormation(int robots, Rng& rng) {
  requireRobots(robots, 2, "C (formation)");
  const auto n = static_cast<std::size_t>(robots);
  std::vector<bool> gps(n), camera(n);
  for (std::size_t i = 0; i < n; ++i) {
    gps[i] = rng.chance(kGpsChance);
    camera[i] = rng.chance(kCameraChance);
  }

  Team team;
  team.setName("C-formation-" + std::to_string(robots));
  const std::array<SensorRow, 4> common{{{"gps", 2.0}, {"camera", 2.0}, {"comm", 0.0}, {"leader", 1.0}}};
  addSensors(team, common);
  for (int i = 2; i <= robots; ++i) team.addSensor(Sensor{"follow_" + robotName(i), 1.0});
  for (int i = 1; i < robots; ++i) team.addSensor(Sensor{linkName(i), 0.5});

  const std::array<TypeRow, 2> types{{
      {"pos", Subject::Self, "own position, measured locally"},
      {"setpoint", Subject::Self, "formation set-point (where to drive)"},
  }};
  addTypes(team, types);
  for (int i = 1; i < robots; ++i)
    team.addInfoType(InfoType{aheadType(i), Subject::Other,
                              "position of " + robotName(i) + ", the robot ahead of " + robotName(i + 1)});

  using K = SchemaKind;
  const std::array<SchemaRow, 4> local{{
      {"ps_odometry", K::Perceptual, {}, {}, "pos", "", 1.0, 0.9},
      {"ps_gps", K::Perceptual, {"gps"}, {}, "pos", "", 0.5, 0.99},
      {"ps_landmark", K::Perceptual, {"camera"}, {}, "pos", "", 1.0, 0.97},
      {"ms_lead", K::Motor, {"leader"}, {"pos"}, "setpoint", "", 0.5, 0.99},
  }};
  addSchemas(team, local);
  for (int i = 2; i <= robots; ++i)
    addSchemaRow(team, {"ms_follow_" + robotName(i),
                        K::Motor,
                        {"follow_" + robotName(i)},
                        {"pos", aheadType(i - 1)},
                        "setpoint",
                        "",
                        0.5,
                        0.99});
  for (int i = 1; i < robots; ++i)
    addSchemaRow(team, {"cs_" + robotName(i) + "_" + robotName(i + 1),
                        K::Communication,
                        {"comm", linkName(i)},
                        {},
                        "pos",
                        aheadType(i),
                        0.5,
                        0.98});

  for (int i = 1; i <= robots; ++i) {
    std::vector<std::string> sensors{"comm"};
    if (i == 1)
      sensors.emplace_back("leader");
    else
      sensors.push_back("follow_" + robotName(i));
    if (i > 1) sensors.push_back(linkName(i - 1));
    if (i < robots) sensors.push_back(linkName(i));
    if (gps[static_cast<std::size_t>(i - 1)]) sensors.emplace_back("gps");
    if (camera[static_cast<std::size_t>(i - 1)]) sensors.emplace_back("camera");
    addRobotWith(team, i, sensors);
  }
  team.setLimits(TeamLimits{3, 3});
  Task task = makeTask(team, "formation", {"setpoint"});
  return Problem{std::move(team), std::move(task)};
}

}  // namespace sbcorla::detail
