// Fuzz target: `sbcorla online`'s event lines, on the spec's example team. An input is JSON
// lines; each is submitted to one session. Every line must be answered (a plan, unchanged or
// an error line), never a crash or an exception; after each, the session's plan must be a
// valid solution of the session's current problem.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "sbcorla/model/validator.hpp"
#include "sbcorla/service/online_driver.hpp"
#include "spec_problem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  sbcorla::OnlineParams params;
  params.repairSeconds = 0.2;
  params.improveAlgo = "ca";
  sbcorla::service::OnlineDriverOptions options;
  options.improveSeconds = 0;  // repair only: an input's outcome must not depend on a thread's timing
  options.brief = true;
  std::size_t answers = 0;
  sbcorla::service::OnlineDriver driver(sbcorla::fuzz::specProblem(), params, options,
                                        [&](const nlohmann::ordered_json& out) {
                                          if (!out.is_object() || !out.contains("type")) {
                                            std::fprintf(stderr, "output without a type: %s\n", out.dump().c_str());
                                            std::abort();
                                          }
                                          ++answers;
                                        });
  std::size_t line = 0, start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view event = text.substr(start, end - start);
    start = end + 1;
    ++line;
    if (event.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    const std::size_t before = answers;
    (void)driver.submit(event, line);
    if (answers == before) {
      std::fprintf(stderr, "line %zu got no answer\n", line);
      std::abort();
    }
    const auto& session = driver.session();
    if (!sbcorla::validate(session.problem(), session.plan().solution).valid()) {
      std::fprintf(stderr, "line %zu left an invalid plan\n", line);
      std::abort();
    }
  }
  driver.finish();
  return 0;
}
