#pragma once
/// @file problem_store.hpp
/// @brief The problems a server holds: posted (team and task texts, checked by the problem
/// reader) or generated (applications A-D), each under an id, the most recent `capacity`
/// kept. A problem is shared: a job or a session that uses one keeps it alive after the store
/// has let it go.

#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/model/task.hpp"

namespace sbcorla::server {

/// @brief A problem as the server holds it.
struct HeldProblem {
  std::string id;
  std::string source;  ///< "upload", "generate A-25 seed 1"
  std::shared_ptr<const Problem> problem;
};

/// @brief The summary the API returns: robots with their sensors, schemas with their kinds,
/// the required types; with the team and task as YAML when `withTexts`.
nlohmann::json problemSummary(const HeldProblem& held, bool withTexts);

class ProblemStore {
 public:
  explicit ProblemStore(std::size_t capacity = 256);

  /// @brief Parses texts as the problem reader does (InputError names the source and line);
  /// `teamSource` and `taskSource` name them in messages.
  HeldProblem add(const std::string& teamText, const std::optional<std::string>& taskText,
                  const std::string& teamSource, const std::string& taskSource);
  /// @brief Generates application `application` ("A".."D") with `robots` robots;
  /// std::invalid_argument for an unknown application or too few robots.
  HeldProblem generate(const std::string& application, int robots, std::uint64_t seed);
  /// @brief A problem given otherwise (a job's inline problem), held like the others.
  HeldProblem hold(Problem problem, std::string source);

  [[nodiscard]] std::optional<HeldProblem> find(const std::string& id) const;
  /// @brief The problems held, the most recent first.
  [[nodiscard]] std::vector<HeldProblem> list() const;

 private:
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::list<HeldProblem> held_;  // most recent first
  std::uint64_t next_ = 1;
};

}  // namespace sbcorla::server
