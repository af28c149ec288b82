#include "sbcorla/evolve/el_params.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace sbcorla {

namespace {

void rate(const char* what, double v) {
  if (!(v >= 0 && v <= 1)) throw std::invalid_argument(fmt::format("{} must be in [0, 1], got {}", what, v));
}

void positive(const char* what, double v) {
  if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("{} must be > 0, got {}", what, v));
}

void weight(const char* what, double v) {
  if (!(v >= 0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("{} must be >= 0, got {}", what, v));
}

void atLeast(const char* what, long long v, long long min) {
  if (v < min) throw std::invalid_argument(fmt::format("{} must be >= {}, got {}", what, min, v));
}

}  // namespace

void ElParams::validate() const {
  atLeast("population (-p)", population, 2);
  if (selected != 0) atLeast("individuals selected for reproduction (--selected, 0 for 2/5 of -p)", selected, 2);
  if (selected > population)
    throw std::invalid_argument(
        fmt::format("individuals selected for reproduction ({}) must not exceed the population (-p {})", selected,
                    population));
  atLeast("generations (-g)", generations, 1);
  atLeast("generations without improvement (-j)", noImprovement, 1);
  rate("intra-robot connection rate (-k)", connectRate);
  rate("inter-robot connection rate (-o)", csConnectRate);
  rate("crossover rate (-r)", crossoverRate);
  rate("mutation rate (-m)", mutationRate);
  rate("tournament selection rate (-w)", tournamentRate);
  weight("cost weight (-c)", weightCost);
  weight("complexity weight (-x)", weightComplexity);
  weight("fulfilled-types weight (-q)", weightTypes);
  weight("assigned-robots weight (-u)", weightRobots);
  positive("maximum cost (-d)", maxCost);
  positive("maximum complexity (-y)", maxComplexity);
  positive("maximum fulfilled types (-t)", maxTypes);
  positive("maximum sensor cost (-e)", maxSensorCost);
  if (maxSubteam) atLeast("maximum sub-team size (-a)", *maxSubteam, 1);
  if (maxHelp) atLeast("maximum robots helped (-b)", *maxHelp, 1);
  atLeast("threads", threads, 0);
}

}  // namespace sbcorla

namespace sbcorla {

namespace {

// One table drives the names, the reader and the writer.
struct Field {
  std::string_view key;
  enum Kind { Int, Real, Bool, OptInt, Seed } kind;
  int ElParams::*i = nullptr;
  double ElParams::*d = nullptr;
  bool ElParams::*b = nullptr;
  std::optional<int> ElParams::*o = nullptr;
};

const std::vector<Field>& fields() {
  static const std::vector<Field> f{
      {"population", Field::Int, &ElParams::population},
      {"selected", Field::Int, &ElParams::selected},
      {"generations", Field::Int, &ElParams::generations},
      {"no_improvement", Field::Int, &ElParams::noImprovement},
      {"connect_rate", Field::Real, nullptr, &ElParams::connectRate},
      {"cs_connect_rate", Field::Real, nullptr, &ElParams::csConnectRate},
      {"crossover_rate", Field::Real, nullptr, &ElParams::crossoverRate},
      {"mutation_rate", Field::Real, nullptr, &ElParams::mutationRate},
      {"fitness_proportionate", Field::Bool, nullptr, nullptr, &ElParams::fitnessProportionate},
      {"tournament_rate", Field::Real, nullptr, &ElParams::tournamentRate},
      {"weight_cost", Field::Real, nullptr, &ElParams::weightCost},
      {"weight_complexity", Field::Real, nullptr, &ElParams::weightComplexity},
      {"weight_types", Field::Real, nullptr, &ElParams::weightTypes},
      {"weight_robots", Field::Real, nullptr, &ElParams::weightRobots},
      {"max_cost", Field::Real, nullptr, &ElParams::maxCost},
      {"max_complexity", Field::Real, nullptr, &ElParams::maxComplexity},
      {"max_types", Field::Real, nullptr, &ElParams::maxTypes},
      {"max_sensor_cost", Field::Real, nullptr, &ElParams::maxSensorCost},
      {"max_subteam", Field::OptInt, nullptr, nullptr, nullptr, &ElParams::maxSubteam},
      {"max_help", Field::OptInt, nullptr, nullptr, nullptr, &ElParams::maxHelp},
      {"delete_alternate_ways", Field::Bool, nullptr, nullptr, &ElParams::deleteAlternateWays},
      {"stop_when_complete", Field::Bool, nullptr, nullptr, &ElParams::stopWhenComplete},
      {"seed", Field::Seed},
      {"threads", Field::Int, &ElParams::threads},
  };
  return f;
}

int toInt(std::string_view key, const nlohmann::json& v) {
  if (!v.is_number_integer() || v.get<std::int64_t>() < std::numeric_limits<int>::min() ||
      v.get<std::int64_t>() > std::numeric_limits<int>::max())
    throw std::invalid_argument(fmt::format("el: {} must be an integer, got {}", key, v.dump()));
  return v.get<int>();
}

}  // namespace

const std::vector<std::string_view>& elParamNames() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> n;
    for (const Field& f : fields()) n.push_back(f.key);
    return n;
  }();
  return names;
}

ElParams elParamsFromJson(const nlohmann::json& params) {
  if (!params.is_object()) throw std::invalid_argument("el: parameters must be a JSON object");
  ElParams p;
  for (const auto& item : params.items()) {
    const auto& all = fields();
    const auto it = std::find_if(all.begin(), all.end(), [&](const Field& f) { return f.key == item.key(); });
    if (it == all.end()) throw std::invalid_argument("el: unknown parameter '" + item.key() + "'");
    const nlohmann::json& v = item.value();
    switch (it->kind) {
      case Field::Int: p.*(it->i) = toInt(it->key, v); break;
      case Field::OptInt: p.*(it->o) = toInt(it->key, v); break;
      case Field::Real:
        if (!v.is_number()) throw std::invalid_argument(fmt::format("el: {} must be a number, got {}", it->key, v.dump()));
        p.*(it->d) = v.get<double>();
        break;
      case Field::Bool:
        if (v.is_boolean()) p.*(it->b) = v.get<bool>();
        else if (v.is_number_integer() && (v.get<std::int64_t>() == 0 || v.get<std::int64_t>() == 1))
          p.*(it->b) = v.get<std::int64_t>() == 1;
        else throw std::invalid_argument(fmt::format("el: {} must be true/false or 1/0, got {}", it->key, v.dump()));
        break;
      case Field::Seed:
        if (!v.is_number_integer() || (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() < 0))
          throw std::invalid_argument(fmt::format("el: seed must be a non-negative integer, got {}", v.dump()));
        p.seed = v.get<std::uint64_t>();
        break;
    }
  }
  p.validate();
  return p;
}

nlohmann::json toJson(const ElParams& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const Field& f : fields()) {
    switch (f.kind) {
      case Field::Int: j[std::string(f.key)] = p.*(f.i); break;
      case Field::Real: j[std::string(f.key)] = p.*(f.d); break;
      case Field::Bool: j[std::string(f.key)] = p.*(f.b); break;
      case Field::OptInt:
        if (p.*(f.o)) j[std::string(f.key)] = *(p.*(f.o));
        break;
      case Field::Seed: j[std::string(f.key)] = p.seed; break;
    }
  }
  return j;
}

}  // namespace sbcorla
