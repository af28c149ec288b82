#pragma once
// A YAML scalar as a JSON parameter value, shared by the readers of study and tune files so
// that `params:` means the same in both.

#include <string>

#include <nlohmann/json.hpp>

#include "sbcorla/io/yaml_fields.hpp"

namespace sbcorla::detail {

/// A YAML scalar as JSON: integer, then number, then true/false, else a string (a quoted
/// scalar is always a string, as "2" is in JSON). Empty scalars are an error at `node`.
nlohmann::json scalarJson(const YamlFields& y, const YAML::Node& node, const std::string& what);

}  // namespace sbcorla::detail
