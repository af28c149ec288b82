#pragma once
// Where tests find the repository, its copy of the contract data and the built CLI.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sbcorla::test {

inline std::filesystem::path sourceDir() { return SBCORLA_SOURCE_DIR; }
/// The project's shared specification folder beside the checkout; absent in a user's clone.
inline std::filesystem::path sharedDir() { return SBCORLA_SHARED_DIR; }
/// The repository's copy of the conformance cases (scripts/refresh_test_data.sh).
inline std::filesystem::path conformanceDir() { return sourceDir() / "tests" / "data" / "conformance"; }
inline std::filesystem::path cliPath() { return SBCORLA_CLI; }

/// A fresh directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

/// Result of running the sbcorla CLI.
struct CliResult {
  int exitCode = -1;
  std::string out;
  std::string err;
};

/// Runs the built `sbcorla` with `args` (no shell interpretation of the arguments).
CliResult runCli(const std::vector<std::string>& args);
/// The same with `standardInput` as the command's standard input (nullopt: /dev/null).
CliResult runCliWithInput(const std::vector<std::string>& args, const std::optional<std::string>& standardInput);
/// Runs `argv[0]` (found on PATH when it has no '/') with the rest as its arguments, standard
/// input /dev/null; exit code 127 when it cannot be run.
CliResult runProgram(const std::vector<std::string>& argv);

/// The specification's example team, task and solution (tests/data/spec_example, docs/model.md).
struct SpecExample {
  std::string team, task, solution;
};
SpecExample specExample();

std::string readText(const std::filesystem::path& path);

}  // namespace sbcorla::test
