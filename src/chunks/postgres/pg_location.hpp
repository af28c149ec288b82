#pragma once
// A PostgreSQL location, `postgresql://[user[:password]@][host][:port][/dbname][?param=value&...]`
// (or `postgres://...`): libpq's connection URI, plus one parameter of sbcorla's own,
// `schema=NAME`, the schema that holds the repository (several repositories can share one
// database; default `public`). Every other parameter goes to libpq as it is.

#include <string>

namespace sbcorla {

struct PgLocation {
  std::string connection;  ///< the URI handed to libpq (without `schema=`)
  std::string schema;      ///< the schema of the repository's tables
  std::string redacted;    ///< the location as given, the password hidden: for messages
};

/// Splits a location; std::invalid_argument (naming it redacted) for one that is not a
/// `postgresql://` or `postgres://` URI, or whose schema is not a plain name (letters,
/// digits and '_', not first a digit, at most 63 bytes).
PgLocation parsePgLocation(const std::string& location);

/// `name` quoted as an SQL identifier.
std::string quotedIdentifier(const std::string& name);

}  // namespace sbcorla
