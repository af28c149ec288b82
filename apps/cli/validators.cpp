#include "validators.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace sbcorla::cli {

namespace {

/// The value as a finite double, or the reason it is not one.
std::string readFinite(const std::string& text, double& value) {
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) return "must be a number, got " + text;
  if (!std::isfinite(value) || errno == ERANGE) return "must be a finite number, got " + text;
  return {};
}

}  // namespace

CLI::Validator nonNegativeFinite() {
  return {[](std::string& text) {
            double v = 0;
            if (std::string why = readFinite(text, v); !why.empty()) return why;
            return v < 0 ? "must be >= 0, got " + text : std::string();
          },
          "NUMBER >= 0", "nonNegativeFinite"};
}

CLI::Validator positiveFinite() {
  return {[](std::string& text) {
            double v = 0;
            if (std::string why = readFinite(text, v); !why.empty()) return why;
            return v > 0 ? std::string() : "must be > 0, got " + text;
          },
          "NUMBER > 0", "positiveFinite"};
}

CLI::Validator nonNegativeInteger() {
  return {[](std::string& text) {
            if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
              return "must be a non-negative integer, got " + text;
            errno = 0;
            (void)std::strtoull(text.c_str(), nullptr, 10);
            return errno == ERANGE ? "must be at most 18446744073709551615, got " + text : std::string();
          },
          "INTEGER >= 0", "nonNegativeInteger"};
}

}  // namespace sbcorla::cli
