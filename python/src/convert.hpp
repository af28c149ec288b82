#pragma once
// JSON values and Python objects, both ways (dicts keep the JSON's key order).

#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

namespace sbcorla::python {

/// `value` as Python data: dict, list, str, int, float, bool, None.
pybind11::object toPython(const nlohmann::json& value);
pybind11::object toPython(const nlohmann::ordered_json& value);

/// Python data as JSON; `what` names it in the TypeError raised for anything else (a set,
/// an object, a dict key that is not a str) and in the ValueError for nan and infinity.
nlohmann::json fromPython(const pybind11::handle& value, const std::string& what);

}  // namespace sbcorla::python
