#include "convert.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

namespace py = pybind11;

namespace sbcorla::python {

namespace {

template <class Json>
py::object convert(const Json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(value.template get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(value.template get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(value.template get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(value.template get<double>());
    case nlohmann::json::value_t::string: return py::str(value.template get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list list(value.size());
      std::size_t i = 0;
      for (const auto& v : value) list[i++] = convert(v);
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [k, v] : value.items()) dict[py::str(k)] = convert(v);
      return dict;
    }
    default: return py::none();  // binary and discarded values never occur in the module's JSON
  }
}

}  // namespace

py::object toPython(const nlohmann::json& value) { return convert(value); }
py::object toPython(const nlohmann::ordered_json& value) { return convert(value); }

nlohmann::json fromPython(const py::handle& value, const std::string& what) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) {
    try {
      if (value.cast<py::int_>() < py::int_(0)) return value.cast<std::int64_t>();
      return value.cast<std::uint64_t>();
    } catch (const py::cast_error&) {
      throw py::value_error(
          fmt::format("{} is out of the range of 64-bit integers, got {}", what, py::repr(value).cast<std::string>()));
    }
  }
  if (py::isinstance<py::float_>(value)) {
    const double v = value.cast<double>();
    if (!std::isfinite(v)) throw py::value_error(fmt::format("{} must be finite, got {}", what, std::to_string(v)));
    return v;
  }
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& [k, v] : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k))
        throw py::type_error(fmt::format("{}: keys must be str, got {}", what, py::repr(k).cast<std::string>()));
      const auto key = k.cast<std::string>();
      object[key] = fromPython(v, what + "['" + key + "']");
    }
    return object;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::json array = nlohmann::json::array();
    std::size_t i = 0;
    for (const auto& v : value) array.push_back(fromPython(v, fmt::format("{}[{}]", what, i++)));
    return array;
  }
  throw py::type_error(fmt::format("{} must be JSON data (dict, list, str, int, float, bool or None), got {}", what,
                                   py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>()));
}

}  // namespace sbcorla::python
