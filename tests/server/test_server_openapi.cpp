// docs/openapi.yaml describes every route the server registers, and nothing else.

#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "sbcorla/server/planning_server.hpp"
#include "support/paths.hpp"

namespace sbcorla::test {
namespace {

TEST(ServerOpenApi, DescribesExactlyTheRegisteredRoutes) {
  const YAML::Node doc = YAML::LoadFile((sourceDir() / "docs" / "openapi.yaml").string());
  ASSERT_TRUE(doc["paths"].IsMap());
  std::set<std::pair<std::string, std::string>> described;
  for (const auto& path : doc["paths"])
    for (const auto& operation : path.second) {
      std::string method = operation.first.as<std::string>();
      for (char& ch : method) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      described.emplace(method, path.first.as<std::string>());
      EXPECT_TRUE(operation.second["responses"])
          << method << " " << path.first.as<std::string>() << " has no responses";
    }
  const server::PlanningServer planner{server::ServerOptions{}};
  std::set<std::pair<std::string, std::string>> registered;
  for (const server::Route& r : planner.routes()) registered.emplace(r.method, r.path);
  for (const auto& [method, path] : registered)
    EXPECT_TRUE(described.count({method, path})) << method << " " << path << " is not in docs/openapi.yaml";
  for (const auto& [method, path] : described)
    EXPECT_TRUE(registered.count({method, path})) << method << " " << path << " is described but not served";
  EXPECT_EQ(registered.size(), planner.routes().size()) << "a route is registered twice";
}

}  // namespace
}  // namespace sbcorla::test
