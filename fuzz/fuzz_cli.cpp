// Fuzz target: the sbcorla command itself, arguments and files together. An input is
// NUL-separated arguments, then (after an empty argument) the content of one file. In the
// arguments @F is that file, @O an output path, @D the run's directory, @T and @K a small
// team and task. Any input must end in an exit status 0-4 (no crash, no exit()), and a run
// that exits 2 (bad input) must have changed no file.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"

namespace {

namespace fs = std::filesystem;

const char* kTeam = R"(
sensors: {gps: {cost: 2.0}, camera: {cost: 2.0}, comm: {}}
info_types:
  f1: {about: self}
  f3: {about: other}
schemas:
  - {name: ps1_gps, kind: perceptual, sensors: [gps],    inputs: [], output: f1, cost: 1.0, success: 0.99}
  - {name: ps5,     kind: perceptual, sensors: [camera], inputs: [], output: f3, cost: 1.0, success: 0.95}
robots:
  - {id: r1, type: 1, sensors: [gps, comm]}
  - {id: r2, type: 2, sensors: [camera, comm]}
)";
const char* kTask = "requires: [f1]\n";

// Commands that finish in milliseconds on small files; solve is given a short time limit.
const std::set<std::string> kCommands{"check", "potential", "solve", "chunks", "params", "--version", "--help"};

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Workspace {
  fs::path dir;
  Workspace() {
    dir = fs::temp_directory_path() / ("sbcorla-fuzz-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    restore();
  }
  void restore() const {
    std::ofstream(dir / "team.yaml", std::ios::trunc) << kTeam;
    std::ofstream(dir / "task.yaml", std::ios::trunc) << kTask;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Workspace ws;
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> args{"sbcorla"};
  std::size_t at = 0;
  while (at <= input.size()) {
    const std::size_t end = std::min(input.find('\0', at), input.size());
    std::string arg = input.substr(at, end - at);
    at = end + 1;
    if (arg.empty()) break;
    if (arg == "@F") arg = (ws.dir / "f").string();
    if (arg == "@O") arg = (ws.dir / "out.json").string();
    if (arg == "@D") arg = ws.dir.string();
    if (arg == "@T") arg = (ws.dir / "team.yaml").string();
    if (arg == "@K") arg = (ws.dir / "task.yaml").string();
    args.push_back(std::move(arg));
    if (args.size() > 24) return -1;
  }
  if (args.size() < 2 || !kCommands.count(args[1])) return -1;
  for (const std::string& a : args)  // keep the run short and inside the workspace
    if (a == "learn" || a == "--trials" || a == "--set" || a == "--max-input-mb" || a == "-g" || a == "-p" ||
        a == "--generations" || a == "--population" ||
        (a.find('/') != std::string::npos && a.rfind(ws.dir.string(), 0) != 0))
      return -1;
  if (args[1] == "solve") {
    for (const std::string& a : args)
      if (a == "--time-limit") return -1;
    args.insert(args.begin() + 2, {"--time-limit", "0.05"});
  }
  const fs::path file = ws.dir / "f";
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << input.substr(std::min(at, input.size()));
  }
  const std::string team = readAll(ws.dir / "team.yaml"), task = readAll(ws.dir / "task.yaml");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Relative paths (scs.db, the default repository) stay inside; libFuzzer's own stay as given.
  const fs::path cwd = fs::current_path();
  fs::current_path(ws.dir);
  const int rc = sbcorla::cli::runCli(static_cast<int>(args.size()), argv.data());
  fs::current_path(cwd);
  if (std::getenv("SBCORLA_FUZZ_CLI_DEBUG")) std::fprintf(stderr, "exit status %d\n", rc);
  if (rc < 0 || rc > 4) {
    std::fprintf(stderr, "exit status %d\n", rc);
    std::abort();
  }
  // Bad input (exit 2) writes nothing: a refused --out over an input leaves it as it was.
  if (rc == 2 && (readAll(ws.dir / "team.yaml") != team || readAll(ws.dir / "task.yaml") != task)) {
    std::fprintf(stderr, "exit 2, yet a file changed\n");
    std::abort();
  }
  ws.restore();  // a run may rightly overwrite them (e.g. --out @T when @T is no input)
  return 0;
}
