#include "postgres/pg_coalitions.hpp"

#include <map>
#include <set>
#include <utility>

#include <fmt/format.h>

#include "postgres/pg_chunks.hpp"
#include "postgres/pg_session.hpp"
#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/coalition_roles.hpp"
#include "store_rows.hpp"

namespace sbcorla::pg_coalitions {

namespace {
std::string_view textOf(const pqxx::field& f) { return {f.c_str(), f.size()}; }
}  // namespace

StoreResult store(pqxx::work& t, const std::string& lockSpace, const std::vector<CoalitionTemplate>& templates) {
  t.exec("LOCK TABLE coalitions IN ROW EXCLUSIVE MODE");
  std::set<std::pair<std::string, std::string>> shapes;
  std::vector<std::string> keys;
  for (const CoalitionTemplate& c : templates) {
    shapes.emplace(store_rows::outputsText(c), store_rows::shapeText(c));
    keys.push_back(c.key());
  }
  std::vector<std::string> outputs, shapeTexts;
  for (const auto& [o, s] : shapes) {
    outputs.push_back(o);
    shapeTexts.push_back(s);
  }
  std::map<std::pair<std::string, std::string>, std::int64_t> shapeIds;
  if (!shapes.empty()) {
    const std::string o = pgArray(outputs), s = pgArray(shapeTexts);
    t.exec_params(
        "INSERT INTO coalition_shapes (outputs, shape) SELECT o, s FROM unnest($1::text[], $2::text[]) AS u(o, s) "
        "ORDER BY md5(o), md5(s) ON CONFLICT DO NOTHING",
        o, s);
    for (const auto& row : t.exec_params(
             "SELECT id, outputs, shape FROM coalition_shapes WHERE (md5(outputs), md5(shape)) IN (SELECT md5(o), "
             "md5(s) FROM unnest($1::text[], $2::text[]) AS u(o, s))",
             o, s))
      shapeIds[{row[1].as<std::string>(), row[2].as<std::string>()}] = row[0].as<std::int64_t>();
  }
  pg_chunks::lockKeys(t, lockSpace, 2, keys);
  StoreResult r;
  for (std::size_t i = 0; i < templates.size(); ++i) {
    const CoalitionTemplate& c = templates[i];
    const std::string o = store_rows::outputsText(c), shape = store_rows::shapeText(c);
    const pqxx::result added = t.exec_params(
        "INSERT INTO coalitions (key, robots, served, cost, fingerprint, outputs, schemas, roles, shape, shape_key, "
        "whole, types, body) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13) ON CONFLICT DO NOTHING "
        "RETURNING id",
        keys[i], static_cast<std::int64_t>(c.robotCount()), static_cast<std::int64_t>(c.servedCount()),
        fmt::format("{}", c.cost()), c.graph.fingerprint, o, schemaSetText(c.graph), coalitionRolesText(c), shape,
        shapeIds.at({o, shape}), everyServedRoleGetsAll(c), coalitionTypesText(c), coalitionToText(c));
    if (!added.empty()) {
      ++r.added;
    } else {
      t.exec_params("UPDATE coalitions SET harvested = harvested + 1 WHERE md5(key) = md5($1) AND key = $1", keys[i]);
      ++r.present;
    }
  }
  return r;
}

std::vector<CoalitionTemplate> all(pqxx::transaction_base& t, SkippedRows* skipped) {
  std::vector<CoalitionTemplate> out;
  for (const auto& row : t.exec("SELECT id, body FROM coalitions ORDER BY id"))
    if (auto c = templateOfRow(row[0].as<std::int64_t>(), textOf(row[1]), skipped)) out.push_back(std::move(*c));
  return out;
}

CoalitionFound serving(pqxx::transaction_base& t, const CoalitionFilter& filter,
                       std::vector<CoalitionCandidate>& candidates, std::vector<std::string>& texts) {
  CoalitionFound found;
  const std::string outputs = store_rows::requiredOutputsText(filter.required);
  // The cheapest (then oldest) of each shape giving these types, with how many rows share it.
  const pqxx::result rows = t.exec_params(
      "SELECT DISTINCT ON (shape_key) id, cost, served, whole, fingerprint, roles, types, COUNT(*) OVER (PARTITION BY "
      "shape_key) FROM coalitions WHERE md5(outputs) = md5($1) AND outputs = $1 ORDER BY shape_key, cost, id",
      outputs);
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    found.read += row[7].as<std::size_t>();
    if (store_rows::servingAccepts(filter, textOf(row[5]), row[3].as<bool>(), textOf(row[4]))) kept.push_back(i);
  }
  found.sameShape = found.read - rows.size();
  found.kept = kept.size();
  texts.clear();
  texts.reserve(2 * kept.size());  // the candidates' views point into it: never reallocated
  for (const std::size_t i : kept) {
    texts.push_back(rows[i][5].as<std::string>());
    texts.push_back(rows[i][6].as<std::string>());
  }
  candidates.clear();
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const auto& row = rows[kept[k]];
    candidates.push_back(
        {row[0].as<std::int64_t>(), row[1].as<double>(), row[2].as<std::size_t>(), texts[2 * k], texts[2 * k + 1]});
  }
  return found;
}

std::optional<CoalitionTemplate> byId(pqxx::transaction_base& t, std::int64_t id, SkippedRows* skipped) {
  const pqxx::result r = t.exec_params("SELECT body FROM coalitions WHERE id = $1", id);
  if (r.empty()) return std::nullopt;
  return templateOfRow(id, textOf(r[0][0]), skipped);
}

std::size_t count(pqxx::transaction_base& t) {
  return t.exec("SELECT COUNT(*) FROM coalitions")[0][0].as<std::size_t>();
}

std::size_t pruneSameShape(pqxx::transaction_base& t, bool dryRun) {
  const std::string dearer =
      "SELECT id FROM (SELECT id, ROW_NUMBER() OVER (PARTITION BY shape_key ORDER BY cost, id) AS rank FROM "
      "coalitions) AS ranked WHERE rank > 1";
  if (dryRun) return t.exec("SELECT COUNT(*) FROM (" + dearer + ") AS d")[0][0].as<std::size_t>();
  t.exec("LOCK TABLE coalitions IN EXCLUSIVE MODE");
  return static_cast<std::size_t>(t.exec("DELETE FROM coalitions WHERE id IN (" + dearer + ")").affected_rows());
}

}  // namespace sbcorla::pg_coalitions
