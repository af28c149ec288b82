// Application D, limited resource (dissertation ch. 5.1; see docs/applications.md). Every
// robot must produce its task output `out` from its own state estimate `est`.
//  - helpers r1..rh carry the `ref` sensor: they localise cheaply (ps_beacon), and from
//    their own estimate they compute a teammate's estimate (ps_reference) and send it
//    (cs_help), received as its own est; help is cheaper than working alone even counting
//    what the helper spends, so a greedy assignment wants it for every robot;
//  - middle robots r(h+1)..r(n-m) carry the `own` sensor and can estimate alone (cost 6.5),
//    but help is far cheaper (2.5 for the pair);
//  - needy robots r(n-m+1)..rn lack `own`: only cs_help gives them est. They carry extra
//    sensors (aux and both side sensors) whose schemas cannot replace help, so that they
//    have more schemas than any middle robot (a greedy CA considers them last).
// h = max(1, round(n / 10)) (halves up), max_help = 2 (1 when n = 3), m = h * max_help:
// the help is exactly enough for the needy robots, not for every robot that would like it.

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "generators.hpp"
#include "team_builder.hpp"

namespace sbcorla::detail {

namespace {

constexpr double kSideAChance = 0.3;
constexpr double kSideBChance = 0.3;

void addDefinitions(Team& team) {
  const std::array<SensorRow, 6> sensors{
      {{"comm", 0.0}, {"own", 3.0}, {"ref", 1.0}, {"aux", 1.0}, {"side_a", 1.0}, {"side_b", 1.5}}};
  addSensors(team, sensors);
  const std::array<TypeRow, 6> types{{
      {"obs", Subject::Self, "own raw observation"},
      {"est", Subject::Self, "own state estimate"},
      {"ref", Subject::Other, "a teammate's state estimate, computed by a helper"},
      {"out", Subject::Self, "task output"},
      {"side", Subject::Self, "side information (refines the estimate or the output)"},
      {"aux", Subject::Self, "auxiliary reading"},
  }};
  addTypes(team, types);
  using K = SchemaKind;
  const std::array<SchemaRow, 14> schemas{{
      {"ps_estimate", K::Perceptual, {}, {"obs"}, "est", "", 1.0, 0.95},
      {"ps_estimate_side", K::Perceptual, {}, {"obs", "side"}, "est", "", 1.2, 0.98},
      {"ms_act", K::Motor, {}, {"est"}, "out", "", 0.5, 0.99},
      {"ms_act_side", K::Motor, {}, {"est", "side"}, "out", "", 0.8, 0.995},
      {"cs_help", K::Communication, {"comm"}, {}, "ref", "est", 0.5, 0.98},
      {"ps_observe", K::Perceptual, {"own"}, {}, "obs", "", 2.0, 0.95},
      {"ps_localise", K::Perceptual, {"own"}, {}, "est", "", 3.5, 0.97},
      {"ps_reference", K::Perceptual, {"ref"}, {"est"}, "ref", "", 1.0, 0.97},
      {"ps_beacon", K::Perceptual, {"ref"}, {}, "est", "", 0.5, 0.99},
      {"ps_aux", K::Perceptual, {"aux"}, {}, "aux", "", 0.5, 0.99},
      {"ps_aux_side", K::Perceptual, {"aux"}, {"aux"}, "side", "", 0.5, 0.98},
      {"ms_act_aux", K::Motor, {"aux"}, {"est", "aux"}, "out", "", 0.4, 0.99},
      {"ps_side_a", K::Perceptual, {"side_a"}, {}, "side", "", 1.0, 0.97},
      {"ps_side_b", K::Perceptual, {"side_b"}, {}, "side", "", 1.5, 0.98},
  }};
  addSchemas(team, schemas);
}

struct Shape {
  int helpers = 1, needy = 1, maxHelp = 1;
};

Shape shapeFor(int robots) {
  if (robots < 3)
    throw std::invalid_argument(
        "application D (limited resource) needs at least 3 robots (one helper, one "
        "middle robot, one needy robot), got " +
        std::to_string(robots));
  Shape s;
  s.maxHelp = robots == 3 ? 1 : 2;
  s.helpers = std::max(1, (robots + 5) / 10);
  s.needy = s.helpers * s.maxHelp;
  return s;
}

}  // namespace

Problem generateLimitedResource(int robots, Rng& rng) {
  const Shape shape = shapeFor(robots);
  Team team;
  team.setName("D-limited-resource-" + std::to_string(robots));
  addDefinitions(team);
  const int firstNeedy = robots - shape.needy + 1;
  for (int i = 1; i <= robots; ++i) {
    std::vector<std::string> sensors{"comm"};
    if (i >= firstNeedy) {
      sensors.insert(sensors.end(), {"aux", "side_a", "side_b"});
    } else {
      sensors.emplace_back("own");
      if (i <= shape.helpers) sensors.emplace_back("ref");
      if (rng.chance(kSideAChance)) sensors.emplace_back("side_a");
      if (rng.chance(kSideBChance)) sensors.emplace_back("side_b");
    }
    addRobotWith(team, i, sensors);
  }
  team.setLimits(TeamLimits{3, shape.maxHelp});
  Task task = makeTask(team, "limited-resource", {"out"});
  return Problem{std::move(team), std::move(task)};
}

}  // namespace sbcorla::detail
