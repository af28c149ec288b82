// Coalition chunks (issue 18, item 2): harvesting coalitions and their parts as templates,
// storing them once, and ECA3 laying them onto a new team; every answer valid.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <set>
#include <string_view>

#include "sbcorla/chunks/chunk_text.hpp"
#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/coalition_roles.hpp"
#include "sbcorla/chunks/coalition_search.hpp"
#include "sbcorla/chunks/coalition_text.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/portfolio/warm_started_exact.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/util/sqlite.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

std::vector<CoalitionTemplate> dissertationTemplates() {
  const Problem p = test::dissertation();
  return harvestCoalitions(p, test::dissertationSolution(p));
}

TEST(Coalitions, DissertationSolutionGivesTheHandWorkedTemplates) {
  // The hand-built solution has two coalitions: r4 alone (GPS), and r3 -> r5 -> {r1, r2}
  // (r3's GPS position feeds r5's derivation, r5 relays to r1 and r2). Parts of the second:
  // r1 and r2 are alike, so a part is fixed by how many of them (0-2), r3 or not, r5 or
  // not: 3 * 2 * 2 - 1 = 11 templates; r4's is the part {r3}.
  const auto templates = dissertationTemplates();
  ASSERT_EQ(templates.size(), 11u);
  const CoalitionTemplate& whole = templates.front();  // largest first
  EXPECT_EQ(whole.robotCount(), 4u);
  EXPECT_EQ(whole.servedCount(), 4u);
  EXPECT_NEAR(whole.cost(), 17.0 - 3.0, 1e-9);  // the solution less r4's ps1_gps and GPS
  std::size_t singles = 0;
  for (const auto& t : templates) {
    if (t.servedCount() != 1) continue;
    ++singles;
    if (t.robotCount() == 1) {
      EXPECT_EQ(t.graph.robotTypes, std::vector<std::string>{"5"});
      EXPECT_NEAR(t.cost(), 3.0, 1e-9);
    }
  }
  EXPECT_EQ(singles, 3u);  // r3 (or r4) alone, r5 with its GPS helper, r1 (or r2) with both
}

TEST(Coalitions, KeysDoNotDependOnRobotIdsOrNodeOrder) {
  const Problem p = test::dissertation();
  TeamSolution s = test::dissertationSolution(p);
  std::reverse(s.edges.begin(), s.edges.end());
  const auto a = dissertationTemplates(), b = harvestCoalitions(p, s);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].key(), b[i].key());
}

TEST(Coalitions, Figure42TextRoundTripAndErrorsWithTheirLine) {
  const auto templates = dissertationTemplates();
  const std::string text = coalitionsToText(templates);
  const auto back = coalitionsFromText("# comment\n" + text, "c.txt");
  ASSERT_EQ(back.size(), templates.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].key(), templates[i].key());
    EXPECT_EQ(back[i].cost(), templates[i].cost());
  }
  EXPECT_EQ(coalitionsToText(back), text);
  // First-level chunks' blocks and coalition blocks share a file; each reader skips the other's.
  const Problem p = test::dissertation();
  const std::string both = chunksToText(harvestChunks(p, test::dissertationSolution(p))) + text;
  EXPECT_EQ(coalitionsFromText(both, "both.txt").size(), templates.size());
  EXPECT_EQ(chunksFromText(both, "both.txt").size(), 3u);
  std::string bad = text;
  bad.replace(bad.find("-> goal:r"), 9, "-> goal:x");
  try {
    coalitionsFromText(bad, "bad.txt");
    FAIL() << "a goal to no role was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(coalitionsFromText("$coalition 0 1 1 1 1 fingerprint x\nrobot 1 5 r0\n", "open.txt"), InputError);
}

TEST(Coalitions, JsonRoundTripAndStoredOnce) {
  const auto templates = dissertationTemplates();
  for (const auto& t : templates) {
    EXPECT_EQ(coalitionFromJson(coalitionToJson(t)).key(), t.key());
    const CoalitionTemplate back = coalitionFromText(coalitionToText(t));
    EXPECT_EQ(back.key(), t.key());
    EXPECT_EQ(back.cost(), t.cost());
  }
  EXPECT_THROW(coalitionFromText("a|b"), std::invalid_argument);
  EXPECT_THROW(coalitionFromText("5|ps1_gps:-:3:-||0:0:f1|3|x"), std::invalid_argument);  // role 3 of 1
  EXPECT_THROW(coalitionFromJson(nlohmann::json::object()), std::invalid_argument);
  test::TempDir dir;
  const auto file = dir.path() / "scs.db";
  const auto store = openStore(file);
  EXPECT_EQ(store->storeCoalitions(templates).added, templates.size());
  const auto again = store->storeCoalitions(templates);
  EXPECT_EQ(again.added, 0u);
  EXPECT_EQ(again.present, templates.size());
  const auto back = openStore(file, StoreAccess::ReadOnly)->allCoalitions();
  ASSERT_EQ(back.size(), templates.size());
  for (std::size_t i = 0; i < back.size(); ++i) EXPECT_EQ(back[i].key(), templates[i].key());
}

TEST(Coalitions, OnlyTheCheapestOfAShapeIsReadAndPruneRemovesTheOthers) {
  auto templates = dissertationTemplates();
  // A dearer twin of the whole coalition: one more instance of a schema its first role already
  // runs (so the same needs, role by role), hence another key but the same shape.
  CoalitionTemplate twin = templates.front();
  ChunkNode extra = twin.graph.nodes.front();
  extra.about = extra.about == kChunkNoRole ? ChunkRole{1} : kChunkNoRole;
  twin.graph.nodes.push_back(extra);
  twin.graph.cost += 1;
  ASSERT_NE(twin.key(), templates.front().key());
  test::TempDir dir;
  const auto file = dir.path() / "scs.db";
  const auto store = openStore(file);
  store->storeCoalitions({twin});
  store->storeCoalitions(templates);
  CoalitionFilter all;
  all.required = {"f1"};
  all.definitionsOk = [](const std::string&, const std::string&) { return true; };
  all.playable = [](std::string_view) { return true; };
  const auto found = store->serving(all);
  EXPECT_EQ(found.read, templates.size() + 1);
  EXPECT_EQ(found.sameShape, 1u);
  ASSERT_EQ(found.templates.size(), templates.size());
  for (const auto& t : found.templates) EXPECT_NE(t.key(), twin.key());
  EXPECT_EQ(store->pruneSameShape(true), 1u);  // a dry run counts
  EXPECT_EQ(store->coalitionCount(), templates.size() + 1);
  EXPECT_EQ(store->pruneSameShape(false), 1u);
  EXPECT_EQ(store->coalitionCount(), templates.size());
  EXPECT_EQ(store->pruneSameShape(false), 0u);
}

/// Another template of `of`'s shape costing `cost`: one more instance of a schema its first
/// role already runs (the same needs, role by role), hence another key.
CoalitionTemplate sameShapeTwin(const CoalitionTemplate& of, double cost) {
  CoalitionTemplate twin = of;
  ChunkNode extra = twin.graph.nodes.front();
  extra.about = extra.about == kChunkNoRole ? ChunkRole{1} : kChunkNoRole;
  twin.graph.nodes.push_back(extra);
  twin.graph.cost = cost;
  return twin;
}

CoalitionFilter acceptingAll() {
  CoalitionFilter all;
  all.required = {"f1"};
  all.definitionsOk = [](const std::string&, const std::string&) { return true; };
  all.playable = [](std::string_view) { return true; };
  return all;
}

std::vector<std::string> keysOf(const std::vector<CoalitionTemplate>& templates) {
  std::vector<std::string> keys;
  for (const auto& t : templates) keys.push_back(t.key());
  return keys;
}

constexpr const char* kOldColumns =
    "id, key, robots, served, cost, fingerprint, outputs, schemas, roles, shape, harvested, body";

/// A copy of `from`'s coalitions as sbcorla wrote them before the shape keys (that version's
/// table and index, no shape_key column).
void writeUnkeyedCopy(const std::filesystem::path& from, const std::filesystem::path& to) {
  { const auto chunksOnly = openStore(to); }  // a repository's chunk tables: every sbcorla wrote them first
  SqliteDatabase db(to);
  db.exec(
      "CREATE TABLE coalitions (id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE, robots INTEGER NOT NULL, served "
      "INTEGER NOT NULL, cost REAL NOT NULL, fingerprint TEXT NOT NULL, outputs TEXT NOT NULL, schemas TEXT NOT NULL, "
      "roles TEXT NOT NULL, shape TEXT NOT NULL, harvested INTEGER NOT NULL DEFAULT 1, body TEXT NOT NULL)");
  db.exec("CREATE INDEX coalitions_by_shape ON coalitions (outputs, shape, cost, id)");
  db.exec("ATTACH DATABASE '" + from.string() + "' AS src");
  db.exec(std::string("INSERT INTO coalitions (") + kOldColumns + ") SELECT " + kOldColumns + " FROM src.coalitions");
  db.exec("DETACH DATABASE src");
}

/// Adds `from`'s rows to `to` as an older sbcorla's INSERT does (it names no shape_key).
void addRowsAsAnOlderSbcorla(const std::filesystem::path& from, const std::filesystem::path& to) {
  SqliteDatabase db(to);
  db.exec("ATTACH DATABASE '" + from.string() + "' AS src");
  const std::string columns = "key, robots, served, cost, fingerprint, outputs, schemas, roles, shape, body";
  db.exec("INSERT INTO coalitions (" + columns + ") SELECT " + columns + " FROM src.coalitions");
  db.exec("DETACH DATABASE src");
}

bool hasShapeKeyColumn(const std::filesystem::path& file) {
  SqliteDatabase db(file, 30000, true);
  SqliteStatement q(db.handle(), "SELECT COUNT(*) FROM pragma_table_info('coalitions') WHERE name = 'shape_key'");
  q.step();
  return q.integer(0) == 1;
}

std::int64_t unkeyedRows(const std::filesystem::path& file) {
  SqliteDatabase db(file, 30000, true);
  SqliteStatement q(db.handle(), "SELECT COUNT(*) FROM coalitions WHERE shape_key IS NULL");
  q.step();
  return q.integer(0);
}

TEST(CoalitionStore, ServesOnlyTheCheapestOfEachShapeInCostOrder) {
  auto templates = dissertationTemplates();
  ASSERT_GE(templates.size(), 3u);
  // A cheaper twin replaces templates[1]; a dearer twin of templates[2] is left out; both
  // stored after the originals (so neither wins as the oldest).
  const CoalitionTemplate cheaper = sameShapeTwin(templates[1], templates[1].cost() - 0.5);
  const CoalitionTemplate dearer = sameShapeTwin(templates[2], templates[2].cost() + 0.5);
  test::TempDir dir;
  const auto store = openStore(dir.path() / "scs.db");
  store->storeCoalitions(templates);
  store->storeCoalitions({cheaper, dearer});
  const auto found = store->serving(acceptingAll());
  EXPECT_EQ(found.read, templates.size() + 2);
  EXPECT_EQ(found.sameShape, 2u);
  ASSERT_EQ(found.templates.size(), templates.size());
  std::vector<std::string> expected = keysOf(templates);
  expected[1] = cheaper.key();
  const auto got = keysOf(found.templates);
  EXPECT_EQ(std::set<std::string>(got.begin(), got.end()), std::set<std::string>(expected.begin(), expected.end()));
  for (std::size_t i = 1; i < found.templates.size(); ++i)
    EXPECT_LE(found.templates[i - 1].cost(), found.templates[i].cost());
  // visitServing() tells of the same templates, unread, with what a search needs first;
  // byId() reads each.
  std::set<std::string> visited;
  const auto counts = store->visitServing(acceptingAll(), [&](const CoalitionCandidate& c) {
    const auto t = store->coalitionById(c.id);
    ASSERT_TRUE(t.has_value());
    EXPECT_EQ(t->cost(), c.cost);
    EXPECT_EQ(t->servedCount(), c.served);
    EXPECT_EQ(coalitionRolesText(*t), c.roles);
    EXPECT_EQ(coalitionTypesText(*t), c.types);
    visited.insert(t->key());
  });
  EXPECT_TRUE(counts.templates.empty());
  EXPECT_EQ(counts.kept, found.templates.size());
  EXPECT_EQ(counts.read, found.read);
  EXPECT_EQ(counts.sameShape, found.sameShape);
  EXPECT_EQ(visited, std::set<std::string>(got.begin(), got.end()));
  EXPECT_FALSE(store->coalitionById(1'000'000).has_value());
  // A filter refusing a shape's cheapest drops the shape: a dearer one is no substitute.
  auto refusing = acceptingAll();
  refusing.definitionsOk = [&](const std::string&, const std::string& fingerprint) {
    return fingerprint != templates[2].graph.fingerprint;
  };
  for (const auto& t : store->serving(refusing).templates)
    EXPECT_NE(t.graph.fingerprint, templates[2].graph.fingerprint);
}

TEST(CoalitionStore, AnOldFileIsReadAsItIsWhenReadOnlyAndUpgradedWhenWritten) {
  auto templates = dissertationTemplates();
  templates.push_back(sameShapeTwin(templates.front(), templates.front().cost() + 1));
  test::TempDir dir;
  const auto keyed = dir.path() / "keyed.db", old = dir.path() / "old.db";
  openStore(keyed)->storeCoalitions(templates);
  const auto expected = openStore(keyed, StoreAccess::ReadOnly)->serving(acceptingAll());
  ASSERT_EQ(expected.sameShape, 1u);
  writeUnkeyedCopy(keyed, old);
  ASSERT_FALSE(hasShapeKeyColumn(old));
  const auto same = [&](const CoalitionFound& f) {
    EXPECT_EQ(keysOf(f.templates), keysOf(expected.templates));
    EXPECT_EQ(f.read, expected.read);
    EXPECT_EQ(f.sameShape, expected.sameShape);
  };
  same(openStore(old, StoreAccess::ReadOnly)->serving(acceptingAll()));
  EXPECT_FALSE(hasShapeKeyColumn(old)) << "a read-only open must never write";
  {
    const auto upgraded = openStore(old);
    EXPECT_TRUE(hasShapeKeyColumn(old));
    EXPECT_EQ(unkeyedRows(old), 0);
    same(upgraded->serving(acceptingAll()));
    EXPECT_EQ(keysOf(upgraded->allCoalitions()), keysOf(openStore(keyed, StoreAccess::ReadOnly)->allCoalitions()));
    EXPECT_EQ(upgraded->storeCoalitions(templates).present, templates.size());  // upgraded once: the keys are stable
  }
  same(openStore(old, StoreAccess::ReadOnly)->serving(acceptingAll()));
  { const auto again = openStore(old); }  // opening an upgraded file again changes nothing
  EXPECT_EQ(unkeyedRows(old), 0);
  same(openStore(old, StoreAccess::ReadOnly)->serving(acceptingAll()));
}

/// A copy of the repository file, through SQLite (the WAL included).
void copyRepository(const std::filesystem::path& from, const std::filesystem::path& to) {
  SqliteDatabase db(from, 30000, true);
  db.exec("VACUUM INTO '" + to.string() + "'");
}

TEST(CoalitionStore, TheTableOfTheCheapestFollowsStoresPrunesAndOlderWriters) {
  // Batches of same-shape twins with seeded costs (ties included: the oldest wins), checked
  // after each batch against the cheapest worked out here from what was stored, and against
  // the read through the shape texts that files without the table get.
  const auto originals = dissertationTemplates();
  struct Stored {
    std::string key;
    std::size_t shape;
    double cost;
  };
  std::vector<Stored> stored;
  std::vector<CoalitionTemplate> last = originals;  // per shape, the latest twin (keys grow)
  test::TempDir dir;
  const auto file = dir.path() / "scs.db";
  const auto expectedKeys = [&] {
    std::vector<const Stored*> best(originals.size(), nullptr);
    for (const Stored& s : stored)  // in the order stored: a tie keeps the older
      if (!best[s.shape] || s.cost < best[s.shape]->cost) best[s.shape] = &s;
    std::set<std::string> keys;
    for (const Stored* b : best) keys.insert(b->key);
    return keys;
  };
  const auto check = [&](const LearnedStore& store, std::size_t rows) {
    const auto found = store.serving(acceptingAll());
    const auto got = keysOf(found.templates);
    EXPECT_EQ(std::set<std::string>(got.begin(), got.end()), expectedKeys());
    EXPECT_EQ(found.read, rows);
    EXPECT_EQ(found.sameShape, rows - originals.size());
    for (std::size_t i = 1; i < found.templates.size(); ++i)
      EXPECT_LE(found.templates[i - 1].cost(), found.templates[i].cost());
  };
  std::mt19937 rng(7);
  {
    const auto store = openStore(file);
    store->storeCoalitions(originals);
    for (std::size_t i = 0; i < originals.size(); ++i) stored.push_back({originals[i].key(), i, originals[i].cost()});
    for (int batch = 0; batch < 4; ++batch) {
      std::vector<CoalitionTemplate> twins;
      for (std::size_t i = 0; i < originals.size(); ++i)
        for (auto k = originals[i].robotCount() > 1 ? rng() % 3 : 0; k-- > 0;) {  // a twin needs role 1
          const double cost = originals[i].cost() + 0.5 * static_cast<double>(static_cast<int>(rng() % 5) - 2);
          last[i] = sameShapeTwin(last[i], cost);
          twins.push_back(last[i]);
          stored.push_back({last[i].key(), i, cost});
        }
      store->storeCoalitions(twins);
      check(*store, stored.size());
    }
  }
  ASSERT_GT(stored.size(), originals.size() + 4);
  const auto legacy = dir.path() / "legacy.db";
  copyRepository(file, legacy);
  SqliteDatabase(legacy).exec("DROP TABLE coalition_cheapest");
  check(*openStore(legacy, StoreAccess::ReadOnly), stored.size());
  check(*openStore(legacy), stored.size());  // rebuilt when opened for writing

  // An older sbcorla deletes the cheapest row of shape 0 without the table: writing opens rebuild it.
  const std::set<std::string> before = expectedKeys();
  const auto gone =
      std::find_if(stored.begin(), stored.end(), [&](const Stored& s) { return s.shape == 0 && before.count(s.key); });
  ASSERT_NE(gone, stored.end());
  {
    SqliteDatabase db(file);
    SqliteStatement del(db.handle(), "DELETE FROM coalitions WHERE key = ?");
    del.bind(1, gone->key).step();
  }
  stored.erase(gone);
  check(*openStore(file), stored.size());

  const auto store = openStore(file);
  EXPECT_EQ(store->pruneSameShape(false), stored.size() - originals.size());
  const std::set<std::string> kept = expectedKeys();
  std::erase_if(stored, [&](const Stored& s) { return !kept.count(s.key); });
  check(*store, originals.size());
}

TEST(CoalitionStore, RowsAnOlderSbcorlaAddsAfterTheUpgradeAreServedAndKeyedLater) {
  const auto templates = dissertationTemplates();
  const CoalitionTemplate cheaper = sameShapeTwin(templates[1], templates[1].cost() - 0.5);
  test::TempDir dir;
  const auto file = dir.path() / "scs.db", extra = dir.path() / "extra.db", all = dir.path() / "all.db";
  openStore(file)->storeCoalitions(templates);
  openStore(extra)->storeCoalitions({cheaper});
  openStore(all)->storeCoalitions(templates);
  openStore(all)->storeCoalitions({cheaper});
  const auto expected = openStore(all, StoreAccess::ReadOnly)->serving(acceptingAll());
  addRowsAsAnOlderSbcorla(extra, file);
  ASSERT_EQ(unkeyedRows(file), 1);
  const auto readOnly = openStore(file, StoreAccess::ReadOnly)->serving(acceptingAll());
  EXPECT_EQ(keysOf(readOnly.templates), keysOf(expected.templates));
  EXPECT_EQ(readOnly.sameShape, 1u);
  EXPECT_EQ(unkeyedRows(file), 1);
  const auto written = openStore(file)->serving(acceptingAll());
  EXPECT_EQ(unkeyedRows(file), 0);
  EXPECT_EQ(keysOf(written.templates), keysOf(expected.templates));
  EXPECT_EQ(written.sameShape, 1u);
}

TEST(Eca3, AnOldRepositoryGivesTheSameSolutionBeforeAndAfterItsUpgrade) {
  const Problem p = test::dissertation();
  auto templates = dissertationTemplates();
  templates.push_back(sameShapeTwin(templates.front(), templates.front().cost() + 1));
  test::TempDir dir;
  const auto keyed = dir.path() / "keyed.db", old = dir.path() / "old.db";
  openStore(keyed)->storeCoalitions(templates);
  writeUnkeyedCopy(keyed, old);
  const auto solve = [&](const std::filesystem::path& repo) {
    Eca3Params params;
    params.orderings = 64;
    return CoalitionSearchSolver(params, openStore(repo, StoreAccess::ReadOnly)).solve(p, Termination{});
  };
  const SolveResult fromKeyed = solve(keyed), fromOld = solve(old);
  EXPECT_FALSE(hasShapeKeyColumn(old));
  { const auto upgrade = openStore(old); }
  const SolveResult fromUpgraded = solve(old);
  for (const SolveResult* r : {&fromOld, &fromUpgraded}) {
    EXPECT_EQ(r->solution.nodes, fromKeyed.solution.nodes);
    EXPECT_EQ(r->figures.cost, fromKeyed.figures.cost);
    EXPECT_EQ(r->stats.extra["templates_read"], fromKeyed.stats.extra["templates_read"]);
    EXPECT_EQ(r->stats.extra["templates_same_shape"], 1);
  }
  EXPECT_NEAR(fromKeyed.figures.cost, 17.0, 1e-9);
}

SolveResult eca3(const Problem& p, std::vector<CoalitionTemplate> templates, std::uint64_t seed = 1) {
  Eca3Params params;
  params.seed = seed;
  params.orderings = 256;
  CoalitionSearchSolver solver(params, std::move(templates));
  return solver.solve(p, Termination{});
}

TEST(Eca3, BadParametersAreRejected) {
  Eca3Params p;
  p.caTrials = 0;
  EXPECT_THROW(CoalitionSearchSolver{p}, std::invalid_argument);
  EXPECT_THROW(makeSolver("eca3", {{"repo", "scs.db"}}), std::invalid_argument);  // a store is given, never named
}

TEST(Eca3, RebuildsTheDissertationOptimumFromItsOwnTemplates) {
  const Problem p = test::dissertation();
  const SolveResult r = eca3(p, dissertationTemplates());
  ASSERT_TRUE(validate(p, r.solution).valid()) << test::dump(validate(p, r.solution));
  EXPECT_TRUE(r.figures.complete);
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9);
  EXPECT_EQ(r.stats.extra["best_from"], "templates");
}

TEST(Eca3, WithoutTemplatesItIsCa) {
  const Problem p = generateApplication(Application::B, 10, 2);
  const SolveResult r = eca3(p, {});
  CaParams ca;
  ca.trials = 1;
  const SolveResult plain = CaSolver(ca).solve(p, Termination{});
  ASSERT_TRUE(validate(p, r.solution).valid());
  EXPECT_EQ(compareSolutions(r.figures, plain.figures), 0);
  EXPECT_EQ(r.stats.extra["packings"], 1);
}

TEST(Eca3, LearnedOnOneTeamValidOnOthersNeverBetterThanTheOptimumSameSeedSameAnswer) {
  for (Application app : {Application::A, Application::B, Application::C, Application::D}) {
    const Problem learnedOn = generateApplication(app, 8, 1);
    CaParams ca;
    ca.trials = 50;
    const SolveResult teacher = CaSolver(ca).solve(learnedOn, Termination{});
    const auto templates = harvestCoalitions(learnedOn, teacher.solution);
    for (std::uint64_t seed : {2, 3}) {
      const Problem target = generateApplication(app, 5, seed);
      const SolveResult r = eca3(target, templates, seed);
      ASSERT_TRUE(validate(target, r.solution).valid()) << test::dump(validate(target, r.solution));
      const SolveResult again = eca3(target, templates, seed);
      EXPECT_EQ(r.solution.nodes, again.solution.nodes);
      EXPECT_EQ(r.figures.cost, again.figures.cost);
      // The exact solver proves A, C and D at this size within a few seconds; on B it returns a
      // bound, which no valid solution beats either.
      const SolveResult exact = WarmStartedExactSolver().solve(target, Termination{}.timeLimit(3));
      if (exact.status == SolveStatus::Optimal) {
        EXPECT_GE(compareSolutions(r.figures, exact.figures), 0) << "app " << static_cast<int>(app) << " seed " << seed;
      } else if (exact.bound) {
        EXPECT_LE(r.figures.assigned.size(), exact.bound->assignedUpper);
        if (r.figures.assigned.size() == exact.bound->assignedUpper && exact.bound->costLower) {
          EXPECT_GE(r.figures.cost, *exact.bound->costLower - 1e-9);
        }
      }
    }
  }
}

TEST(Eca3Cli, LearnStoresCoalitionsAndSolveUsesThem) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const std::string team = (ex / "team.yaml").string(), task = (ex / "task.yaml").string();
  const auto repo = (dir.path() / "scs.db").string(), out = (dir.path() / "eca3.json").string();
  auto r =
      test::runCli({"learn", "--team", team, "--task", task, "--repo", repo, "--algo", "exact", "--time-limit", "20"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("coalition templates"), std::string::npos) << r.out;
  r = test::runCli({"solve", "--team", team, "--task", task, "--algo", "eca3", "--repo", repo, "--set", "orderings=256",
                    "--out", out});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("5 of 5 robots assigned, cost 17"), std::string::npos) << r.out;
  EXPECT_EQ(test::runCli({"check", "--team", team, "--task", task, "--solution", out}).exitCode, 0);
  // Exported as JSON and imported into another repository, the templates are kept.
  const auto exported = (dir.path() / "chunks.json").string(), other = (dir.path() / "other.db").string();
  ASSERT_EQ(test::runCli({"chunks", "export", "--repo", repo, "--out", exported}).exitCode, 0);
  r = test::runCli({"chunks", "import", "--repo", other, exported});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(openStore(other, StoreAccess::ReadOnly)->coalitionCount(),
            openStore(repo, StoreAccess::ReadOnly)->coalitionCount());
  EXPECT_GT(openStore(other, StoreAccess::ReadOnly)->coalitionCount(), 0u);
  // The text format (Figure 4.2 with a coalition section) keeps them as well.
  const auto txt = (dir.path() / "chunks.txt").string(), fromText = (dir.path() / "text.db").string();
  ASSERT_EQ(test::runCli({"chunks", "export", "--repo", repo, "--format", "text", "--out", txt}).exitCode, 0);
  r = test::runCli({"chunks", "import", "--repo", fromText, txt});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(openStore(fromText, StoreAccess::ReadOnly)->coalitionCount(),
            openStore(repo, StoreAccess::ReadOnly)->coalitionCount());
  // Harvesting a solution stores its templates too.
  const auto third = (dir.path() / "third.db").string();
  r = test::runCli({"chunks", "harvest", "--repo", third, "--team", team, "--task", task, "--solution",
                    (ex / "solution.json").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("harvested 11 coalition templates: 11 new"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace sbcorla
