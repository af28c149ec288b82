// Parameter tables (util/param_table.hpp) and the registry built from them: unknown keys,
// types and ranges rejected with the parameter named, round trips, text values, embedding,
// and docs/parameters.md generated from the tables.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/util/param_table.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

using ::testing::HasSubstr;

struct Inner {
  int depth = 4;
};

struct Demo {
  std::uint64_t count = 3;
  double rate = 0.5;
  bool flag = true;
  std::string name = "x";
  std::vector<std::string> names{"a"};
  std::optional<int> cap;
  Inner inner;
};

ParamTable<Inner> innerTable() {
  ParamTable<Inner> t("inner");
  t.add("depth", SBCORLA_FIELD(depth), atLeast(1), "how deep");
  return t;
}

const ParamTable<Demo>& demoTable() {
  static const ParamTable<Inner> inner = innerTable();
  static const ParamTable<Demo> table = [] {
    ParamTable<Demo> t("demo");
    t.add("count", SBCORLA_FIELD(count), anyValue<std::uint64_t>(), "a count");
    t.add("rate", SBCORLA_FIELD(rate), between(0.0, 1.0), "a rate", "the rate (-r)");
    t.addFlag("flag", SBCORLA_FIELD(flag), "a flag");
    t.addText("name", SBCORLA_FIELD(name), "a name");
    t.addNames("names", SBCORLA_FIELD(names), "names");
    t.addOptional("cap", SBCORLA_FIELD(cap), atLeast(2), "a cap");
    t.embed(inner, SBCORLA_FIELD(inner));
    t.rule([](const Demo& d) {
      if (d.count == 7) throw std::invalid_argument("count must not be 7");
    });
    return t;
  }();
  return table;
}

std::string errorOf(const nlohmann::json& j) {
  try {
    static_cast<void>(demoTable().fromJson(j));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(ParamTable, ReadsEveryKindOfFieldAndKeepsDefaults) {
  const Demo d = demoTable().fromJson(
      {{"count", 9}, {"rate", 0.25}, {"flag", 0}, {"name", "y"}, {"names", {"p", "q"}}, {"cap", 3}, {"depth", 6}});
  EXPECT_EQ(d.count, 9u);
  EXPECT_DOUBLE_EQ(d.rate, 0.25);
  EXPECT_FALSE(d.flag);
  EXPECT_EQ(d.name, "y");
  EXPECT_EQ(d.names, (std::vector<std::string>{"p", "q"}));
  EXPECT_EQ(d.cap, 3);
  EXPECT_EQ(d.inner.depth, 6);
  const Demo defaults = demoTable().fromJson(nlohmann::json::object());
  EXPECT_EQ(defaults.count, 3u);
  EXPECT_FALSE(defaults.cap.has_value());
  // Written back, read again: the same struct.
  const nlohmann::json j = demoTable().toJson(d);
  EXPECT_EQ(demoTable().toJson(demoTable().fromJson(j)), j);
  EXPECT_FALSE(demoTable().toJson(defaults).contains("cap")) << "an unset optional is left out";
}

TEST(ParamTable, RejectsWithTheParameterNamed) {
  EXPECT_THAT(errorOf({{"nope", 1}}), HasSubstr("demo: unknown parameter 'nope' (it has: count, rate, flag"));
  EXPECT_EQ(errorOf({{"rate", 1.3}}), "the rate (-r) must be in [0, 1], got 1.3");
  EXPECT_EQ(errorOf({{"rate", "fast"}}), "demo: rate must be a number, got \"fast\"");
  EXPECT_EQ(errorOf({{"count", -5}}), "demo: count must be a non-negative integer, got -5");
  EXPECT_EQ(errorOf({{"count", 2.5}}), "demo: count must be an integer, got 2.5");
  EXPECT_EQ(errorOf({{"flag", 2}}), "demo: flag must be true/false or 1/0, got 2");
  EXPECT_EQ(errorOf({{"cap", 1}}), "cap must be >= 2, got 1");
  EXPECT_EQ(errorOf({{"depth", 0}}), "depth must be >= 1, got 0");
  EXPECT_EQ(errorOf({{"names", "p"}}), "demo: names must be a list of names, got \"p\"");
  EXPECT_EQ(errorOf({{"count", 7}}), "count must not be 7");
  EXPECT_EQ(errorOf(nlohmann::json::array()), "demo: parameters must be a JSON object");
  Demo bad;
  bad.rate = std::numeric_limits<double>::quiet_NaN();
  try {
    demoTable().check(bad);
    FAIL() << "nan accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "the rate (-r) must be in [0, 1], got nan");
  }
}

TEST(ParamTable, TextValuesFollowTheParametersType) {
  EXPECT_EQ(demoTable().valueFromText("names", "p, q,r"), nlohmann::json({"p", "q", "r"}));
  EXPECT_EQ(demoTable().valueFromText("name", "12"), nlohmann::json("12")) << "a text parameter stays text";
  EXPECT_EQ(demoTable().valueFromText("count", "12"), nlohmann::json(12));
  EXPECT_EQ(demoTable().valueFromText("rate", "0.5"), nlohmann::json(0.5));
  EXPECT_THROW(static_cast<void>(demoTable().valueFromText("nope", "1")), std::invalid_argument);
}

TEST(ParamTable, DocumentsRangesAndDefaults) {
  const auto info = demoTable().info();
  ASSERT_EQ(info.size(), 7u);
  EXPECT_EQ(info[0].key, "count");
  EXPECT_EQ(info[0].range, "");
  EXPECT_EQ(info[0].defaultValue, "3");
  EXPECT_EQ(info[1].range, "[0, 1]");
  EXPECT_EQ(info[1].defaultValue, "0.5");
  EXPECT_EQ(info[5].range, ">= 2");
  EXPECT_EQ(info[6].key, "depth");
  EXPECT_EQ(between(0.0, 1.0, true, false).text(), "(0, 1]");
  EXPECT_EQ(above(0.0).text(), "> 0");
}

TEST(Registry, EveryEntryBuildsFromItsDefaultsAndRejectsUnknownKeys) {
  for (const SolverEntry& e : solverRegistry()) {
    EXPECT_NO_THROW(static_cast<void>(e.make(nlohmann::json::object(), {}))) << e.name;
    EXPECT_THROW(static_cast<void>(e.make({{"no_such_parameter", 1}}, {})), std::invalid_argument) << e.name;
    EXPECT_FALSE(e.parameters.empty()) << e.name;
    for (const ParamInfo& p : e.parameters) EXPECT_FALSE(p.help.empty()) << e.name << " " << p.key;
    EXPECT_EQ(makeSolver(e.name)->name(), e.name);
  }
  EXPECT_THAT(solverNames(), HasSubstr("ca, ra, sensors, el"));
  EXPECT_EQ(findSolver("simplex"), nullptr);
}

TEST(Registry, DocsParametersMdIsGeneratedFromTheTables) {
  const std::string docs = test::readText(test::sourceDir() / "docs" / "parameters.md");
  const std::string generated = parametersMarkdown();
  EXPECT_NE(docs.find(generated), std::string::npos)
      << "docs/parameters.md is out of date: regenerate it with `sbcorla params --markdown`";
}

}  // namespace
}  // namespace sbcorla
