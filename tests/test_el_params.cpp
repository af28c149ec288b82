// EL's parameters: Table A.3's defaults, and every bad value rejected with its name and value.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sbcorla/evolve/el_params.hpp"

namespace sbcorla {
namespace {

TEST(ElParams, DefaultsAreTableA3AndValid) {
  const ElParams p;
  EXPECT_EQ(p.population, 500);
  EXPECT_EQ(p.generations, 100);
  EXPECT_EQ(p.noImprovement, 20);
  EXPECT_EQ(p.selectedCount(), 200);  // Table 4.1: 200 of 500
  ElParams small;
  small.population = 100;
  EXPECT_EQ(small.selectedCount(), 40);
  EXPECT_DOUBLE_EQ(p.connectRate, 0.8);
  EXPECT_DOUBLE_EQ(p.csConnectRate, 0.8);
  EXPECT_DOUBLE_EQ(p.crossoverRate, 0.6);
  EXPECT_DOUBLE_EQ(p.mutationRate, 0.005);
  EXPECT_TRUE(p.fitnessProportionate);
  EXPECT_DOUBLE_EQ(p.tournamentRate, 0.8);
  EXPECT_DOUBLE_EQ(p.weightCost, 0.2);
  EXPECT_DOUBLE_EQ(p.weightComplexity, 0.4);
  EXPECT_DOUBLE_EQ(p.weightTypes, 0.0);
  EXPECT_DOUBLE_EQ(p.weightRobots, 0.4);
  EXPECT_DOUBLE_EQ(p.maxCost, 30);
  EXPECT_DOUBLE_EQ(p.maxComplexity, 200);
  EXPECT_DOUBLE_EQ(p.maxTypes, 50);
  EXPECT_DOUBLE_EQ(p.maxSensorCost, 30);
  EXPECT_FALSE(p.maxSubteam.has_value());  // the team's limits unless -a/-b are given
  EXPECT_NO_THROW(p.validate());
}

struct Bad {
  const char* name;
  std::function<void(ElParams&)> set;
  const char* message;
};

class ElParamsRejects : public ::testing::TestWithParam<Bad> {};

TEST_P(ElParamsRejects, NamesTheParameterAndTheValue) {
  ElParams p;
  GetParam().set(p);
  try {
    p.validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), GetParam().message);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Values, ElParamsRejects,
    ::testing::Values(
        Bad{"MutationAboveOne", [](ElParams& p) { p.mutationRate = 1.3; },
            "mutation rate (-m) must be in [0, 1], got 1.3"},
        Bad{"NegativeCrossover", [](ElParams& p) { p.crossoverRate = -0.1; },
            "crossover rate (-r) must be in [0, 1], got -0.1"},
        Bad{"NaNConnectRate", [](ElParams& p) { p.connectRate = std::nan(""); },
            "intra-robot connection rate (-k) must be in [0, 1], got nan"},
        Bad{"TinyPopulation", [](ElParams& p) { p.population = 1; }, "population (-p) must be >= 2, got 1"},
        Bad{"SelectedAbovePopulation",
            [](ElParams& p) {
              p.population = 50;
              p.selected = 200;
            },
            "individuals selected for reproduction (200) must not exceed the population (-p 50)"},
        Bad{"ZeroGenerations", [](ElParams& p) { p.generations = 0; }, "generations (-g) must be >= 1, got 0"},
        Bad{"NegativeWeight", [](ElParams& p) { p.weightCost = -1; }, "cost weight (-c) must be >= 0, got -1"},
        Bad{"ZeroMaxCost", [](ElParams& p) { p.maxCost = 0; }, "maximum cost (-d) must be > 0, got 0"},
        Bad{"ZeroMss", [](ElParams& p) { p.maxSubteam = 0; }, "maximum sub-team size (-a) must be >= 1, got 0"}),
    [](const auto& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace sbcorla
