#pragma once
/// @file tune_report.hpp
/// @brief What `sbcorla tune` writes: the best settings per application (YAML, usable as a
/// study's `params:` or as `sbcorla solve --algo el --set ...`), the whole result as JSON
/// (rounds, scores, importance, the test comparison), a readable summary, and a study that
/// reruns the test comparison with `sbcorla experiment`.

#include <string>

#include <nlohmann/json.hpp>

#include "sbcorla/experiment/tune.hpp"

namespace sbcorla {

/// @brief `--set KEY=VALUE` for every key of `params`, space-separated.
std::string setFlags(const nlohmann::json& params);
/// @brief The best settings per application, as YAML.
std::string bestSettingsYaml(const TuneSpec& spec, const TuneResult& result);
/// @brief Everything the tune found, as JSON (docs/tuning.md lists the fields).
nlohmann::json tuneReportJson(const TuneSpec& spec, const TuneResult& result);
/// @brief The summary printed at the end: per application the chosen settings, their scores
/// against the defaults', the parameters by importance and the test comparison.
std::string tuneSummaryText(const TuneSpec& spec, const TuneResult& result);
/// @brief A study (variants quick and full alike) of the test comparison: the defaults and
/// the tuned settings of each application on the test teams, with the very runs (keys) the
/// tune ran, so that `sbcorla experiment` on the tune's CSV finds them done.
/// `command` is quoted in its header comment.
std::string comparisonStudyYaml(const TuneSpec& spec, const TuneResult& result, const std::string& command);

}  // namespace sbcorla
