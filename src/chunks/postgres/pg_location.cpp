#include "postgres/pg_location.hpp"

#include <cctype>
#include <stdexcept>
#include <vector>

#include "sbcorla/chunks/store_factory.hpp"

namespace sbcorla {

namespace {

bool plainName(const std::string& name) {
  if (name.empty() || name.size() > 63 || std::isdigit(static_cast<unsigned char>(name.front())) != 0) return false;
  for (const char c : name)
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') return false;
  return true;
}

}  // namespace

PgLocation parsePgLocation(const std::string& location) {
  PgLocation out;
  out.redacted = redactedLocation(location);
  const std::size_t colon = location.find(':');
  std::string scheme = location.substr(0, colon);
  for (char& c : scheme) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (colon == std::string::npos || (scheme != "postgresql" && scheme != "postgres") ||
      location.compare(colon, 3, "://") != 0)
    throw std::invalid_argument(out.redacted +
                                ": a PostgreSQL location is a URI, "
                                "postgresql://[user[:password]@][host][:port][/dbname][?schema=NAME&...]");
  // libpq knows the scheme in lower case only.
  std::string rest = location.substr(colon);
  std::string query;
  if (const std::size_t q = rest.find('?'); q != std::string::npos) {
    query = rest.substr(q + 1);
    rest.erase(q);
  }
  out.schema = "public";
  std::string kept;
  for (std::size_t at = 0; at <= query.size() && !query.empty();) {
    const std::size_t end = std::min(query.find('&', at), query.size());
    const std::string param = query.substr(at, end - at);
    if (param.rfind("schema=", 0) == 0) {
      out.schema = param.substr(7);
      if (!plainName(out.schema))
        throw std::invalid_argument(out.redacted + ": schema '" + out.schema +
                                    "' is not a plain name (letters, digits and '_', not first a digit, at most 63)");
    } else if (!param.empty()) {
      kept += (kept.empty() ? "?" : "&") + param;
    }
    at = end + 1;
  }
  out.connection = "postgresql" + rest + kept;
  return out;
}

std::string quotedIdentifier(const std::string& name) {
  std::string out = "\"";
  for (const char c : name) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace sbcorla
