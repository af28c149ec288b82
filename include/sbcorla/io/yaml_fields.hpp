#pragma once
/// @file yaml_fields.hpp
/// @brief Typed, located access to yaml-cpp nodes (for the readers of YAML files, here and in
/// the experiment layer): every failure becomes an InputError naming the
/// file, the line and the offending value.

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "sbcorla/io/input_error.hpp"

namespace sbcorla::detail {

class YamlFields {
 public:
  explicit YamlFields(std::string source) : source_(std::move(source)) {}

  [[nodiscard]] const std::string& source() const { return source_; }

  /// Loads exactly one YAML document; syntax errors carry their position.
  [[nodiscard]] YAML::Node load(const std::string& text) const;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const;
  [[noreturn]] void fail(const YAML::Mark& at, const std::string& message) const;

  /// Requires a map whose keys are distinct scalars among `allowed`.
  void checkMap(const YAML::Node& node, std::string_view what, std::initializer_list<std::string_view> allowed) const;
  /// Requires a map with distinct scalar keys (any names).
  void checkOpenMap(const YAML::Node& node, std::string_view what) const;

  /// The value under `key` (undefined when absent); the map must have been checked.
  [[nodiscard]] static YAML::Node get(const YAML::Node& map, std::string_view key);
  [[nodiscard]] static bool present(const YAML::Node& node) { return node.IsDefined() && !node.IsNull(); }

  [[nodiscard]] std::string scalar(const YAML::Node& node, std::string_view what) const;
  /// A scalar that is a valid name (letters, digits, '_', '-', '.').
  [[nodiscard]] std::string name(const YAML::Node& node, std::string_view what) const;
  [[nodiscard]] double number(const YAML::Node& node, std::string_view what) const;
  [[nodiscard]] long long integer(const YAML::Node& node, std::string_view what) const;
  /// The elements of a sequence; a null value counts as empty.
  [[nodiscard]] std::vector<YAML::Node> sequence(const YAML::Node& node, std::string_view what) const;

 private:
  std::string source_;
};

}  // namespace sbcorla::detail
