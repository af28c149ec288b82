#include "support/paths.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace sbcorla::test {

TempDir::TempDir() {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto p = std::filesystem::temp_directory_path() /
             ("sbcorla-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    if (std::filesystem::create_directory(p)) {
      path_ = p;
      return;
    }
  }
  throw std::runtime_error("cannot create a temp directory");
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::filesystem::path TempDir::write(const std::string& name, const std::string& content) const {
  auto p = path_ / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliResult runCli(const std::vector<std::string>& args) { return runCliWithInput(args, std::nullopt); }

namespace {

CliResult run(std::vector<std::string> all, const std::optional<std::string>& standardInput) {
  TempDir tmp;
  const auto outPath = tmp.path() / "out";
  const auto errPath = tmp.path() / "err";
  const auto inPath = standardInput ? tmp.write("in", *standardInput) : std::filesystem::path("/dev/null");
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, inPath.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return {127, "", "cannot run " + all[0]};
  int status = 0;
  waitpid(pid, &status, 0);
  CliResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = readText(outPath);
  r.err = readText(errPath);
  return r;
}

}  // namespace

CliResult runCliWithInput(const std::vector<std::string>& args, const std::optional<std::string>& standardInput) {
  std::vector<std::string> all{cliPath().string()};
  all.insert(all.end(), args.begin(), args.end());
  return run(std::move(all), standardInput);
}

CliResult runProgram(const std::vector<std::string>& argv) { return run(argv, std::nullopt); }

SpecExample specExample() {
  const auto dir = sourceDir() / "tests" / "data" / "spec_example";
  return {readText(dir / "team.yaml"), readText(dir / "task.yaml"), readText(dir / "solution.json")};
}

}  // namespace sbcorla::test
