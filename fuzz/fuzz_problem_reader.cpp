// Fuzz target: the team/task parser. Any input must either parse or raise InputError;
// whatever parses must write back to YAML that parses to the same text (round trip).
// Any other exception or a crash is a bug.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/problem_writer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sbcorla::ParsedTeamFile parsed;
  try {
    parsed = sbcorla::parseTeamText(text, "fuzz.yaml");
  } catch (const sbcorla::InputError&) {
    return 0;
  }
  const std::string yaml = sbcorla::teamToYaml(parsed.team);
  try {
    const auto again = sbcorla::parseTeamText(yaml, "roundtrip.yaml");
    if (sbcorla::teamToYaml(again.team) != yaml) {
      std::fprintf(stderr, "team round trip changed the text:\n%s\n", yaml.c_str());
      std::abort();
    }
    if (parsed.task) {
      const std::string task = sbcorla::taskToYaml(parsed.team, *parsed.task);
      const auto t2 = sbcorla::parseTaskText(task, "roundtrip-task.yaml", again.team);
      if (t2.required != parsed.task->required) std::abort();
    }
  } catch (const sbcorla::InputError& e) {
    std::fprintf(stderr, "written team does not parse: %s\n%s\n", e.what(), yaml.c_str());
    std::abort();
  }
  return 0;
}
