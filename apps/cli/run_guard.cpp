#include "run_guard.hpp"
#include "validators.hpp"

#include <fmt/format.h>

#include "sbcorla/util/memory.hpp"

namespace sbcorla::cli {

void addMemoryLimitOption(CLI::App* app, std::optional<double>& megabytes) {
  const auto machine = static_cast<double>(physicalMemoryBytes()) / (1024.0 * 1024.0);
  app->add_option("--memory-limit", megabytes,
                  fmt::format("MB of resident memory the run may hold (default: half the machine's, {:.0f}); past "
                              "it the search stops and writes its best (stopped_by: memory_limit), and large "
                              "bounds give up earlier",
                              service::kDefaultMemoryShare * machine))
      ->check(positiveFinite());
}

}  // namespace sbcorla::cli
