#include "sbcorla/evolve/island_codec.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace sbcorla {

namespace {

constexpr std::uint32_t kMagic = 0x51534c49;  // "ILSQ": island reports, this layout
constexpr std::uint32_t kVersion = 1;

class Writer {
 public:
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }  // every bit: decisions compare doubles
  void size(std::size_t v) { u64(v); }
  void text(const std::string& s) {
    size(s.size());
    out_ += s;
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : in_(bytes) {}
  std::uint8_t u8() {
    need(1);
    return static_cast<std::uint8_t>(in_[at_++]);
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t{u8()} << (8 * i);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t{u8()} << (8 * i);
    return v;
  }
  double f64() { return std::bit_cast<double>(u64()); }
  /// A count of items of at least `itemBytes` each: no more than the bytes left can hold.
  std::size_t count(std::size_t itemBytes) {
    const std::uint64_t n = u64();
    if (itemBytes > 0 && n > (in_.size() - at_) / itemBytes) fail("a count beyond the bytes");
    return static_cast<std::size_t>(n);
  }
  std::string text() {
    const std::size_t n = count(1);
    std::string s(in_.substr(at_, n));
    at_ += n;
    return s;
  }
  [[nodiscard]] bool done() const { return at_ == in_.size(); }
  [[noreturn]] static void fail(const char* what) {
    throw std::runtime_error(std::string("island reports: malformed message: ") + what);
  }

 private:
  void need(std::size_t n) const {
    if (in_.size() - at_ < n) fail("truncated");
  }
  std::string_view in_;
  std::size_t at_ = 0;
};

void put(Writer& w, const NodeRef& r) {
  w.u8(static_cast<std::uint8_t>(r.kind));
  w.u32(r.index);
}
NodeRef getNodeRef(Reader& r) {
  const std::uint8_t kind = r.u8();
  if (kind > static_cast<std::uint8_t>(NodeRef::Kind::Goal)) Reader::fail("a node kind");
  return {static_cast<NodeRef::Kind>(kind), r.u32()};
}

void put(Writer& w, const TeamSolution& s) {
  w.size(s.nodes.size());
  for (const SchemaInstance& n : s.nodes) {
    w.u32(n.robot);
    w.u32(n.schema);
    w.u8(static_cast<std::uint8_t>(n.role));
    w.u32(n.about);
  }
  w.size(s.edges.size());
  for (const SolutionEdge& e : s.edges) {
    put(w, e.from);
    put(w, e.to);
    w.u32(e.info);
  }
  w.size(s.labels.size());
  for (const std::string& l : s.labels) w.text(l);
}
TeamSolution getSolution(Reader& r) {
  TeamSolution s;
  s.nodes.resize(r.count(13));
  for (SchemaInstance& n : s.nodes) {
    n.robot = r.u32();
    n.schema = r.u32();
    const std::uint8_t role = r.u8();
    if (role > static_cast<std::uint8_t>(Role::Receive)) Reader::fail("a role");
    n.role = static_cast<Role>(role);
    n.about = r.u32();
  }
  s.edges.resize(r.count(14));
  for (SolutionEdge& e : s.edges) {
    e.from = getNodeRef(r);
    e.to = getNodeRef(r);
    e.info = r.u32();
  }
  s.labels.resize(r.count(8));
  for (std::string& l : s.labels) l = r.text();
  return s;
}

void put(Writer& w, const PrunedSolution& p) {
  put(w, p.solution);
  w.size(p.figures.assigned.size());
  for (RobotId id : p.figures.assigned) w.u32(id);
  w.u8(p.figures.complete ? 1 : 0);
  w.f64(p.figures.cost);
  w.f64(p.figures.successProbability);
  w.size(p.fulfilledTypes);
  w.u8(p.cut ? 1 : 0);
}
PrunedSolution getPruned(Reader& r) {
  PrunedSolution p;
  p.solution = getSolution(r);
  p.figures.assigned.resize(r.count(4));
  for (RobotId& id : p.figures.assigned) id = r.u32();
  p.figures.complete = r.u8() != 0;
  p.figures.cost = r.f64();
  p.figures.successProbability = r.f64();
  p.fulfilledTypes = static_cast<std::size_t>(r.u64());
  p.cut = r.u8() != 0;
  return p;
}

void put(Writer& w, const GenerationRecord& g) {
  const GenerationReport& row = g.row;
  w.u32(static_cast<std::uint32_t>(row.generation));
  w.f64(row.bestFitness);
  w.f64(row.cost);
  w.size(row.complexity);
  w.size(row.assigned);
  w.size(row.fulfilledTypes);
  w.f64(row.meanFitness);
  w.f64(row.elapsedSeconds);
  put(w, g.fittest);
  w.u8(g.candidate ? 1 : 0);
  if (g.candidate) put(w, *g.candidate);
  w.f64(g.maxCost);
  w.size(g.maxComplexity);
  w.size(g.maxTypes);
  w.u64(g.evaluations);
  w.u8(g.partial ? 1 : 0);
}
GenerationRecord getRecord(Reader& r) {
  GenerationRecord g;
  g.row.generation = static_cast<int>(r.u32());
  g.row.bestFitness = r.f64();
  g.row.cost = r.f64();
  g.row.complexity = static_cast<std::size_t>(r.u64());
  g.row.assigned = static_cast<std::size_t>(r.u64());
  g.row.fulfilledTypes = static_cast<std::size_t>(r.u64());
  g.row.meanFitness = r.f64();
  g.row.elapsedSeconds = r.f64();
  g.fittest = getSolution(r);
  if (r.u8() != 0) g.candidate = getPruned(r);
  g.maxCost = r.f64();
  g.maxComplexity = static_cast<std::size_t>(r.u64());
  g.maxTypes = static_cast<std::size_t>(r.u64());
  g.evaluations = r.u64();
  g.partial = r.u8() != 0;
  return g;
}

void put(Writer& w, const Migrant& m) {
  w.size(m.genome.size());
  w.size(m.genome.words().size());
  for (std::uint64_t word : m.genome.words()) w.u64(word);
  put(w, m.pruned);
  w.f64(m.fitness.value);
  w.u8(static_cast<std::uint8_t>((m.fitness.costExceeded ? 1 : 0) | (m.fitness.complexityExceeded ? 2 : 0) |
                                 (m.fitness.typesExceeded ? 4 : 0)));
}
Migrant getMigrant(Reader& r) {
  Migrant m;
  const auto connections = static_cast<std::size_t>(r.u64());
  std::vector<std::uint64_t> words(r.count(8));
  for (std::uint64_t& word : words) word = r.u64();
  try {
    m.genome = Genome::fromWords(connections, std::move(words));
  } catch (const std::invalid_argument&) {
    Reader::fail("a genome");
  }
  m.pruned = getPruned(r);
  m.fitness.value = r.f64();
  const std::uint8_t flags = r.u8();
  m.fitness.costExceeded = (flags & 1) != 0;
  m.fitness.complexityExceeded = (flags & 2) != 0;
  m.fitness.typesExceeded = (flags & 4) != 0;
  return m;
}

}  // namespace

std::string encodeIslandReports(const std::vector<IslandReport>& reports) {
  Writer w;
  w.u32(kMagic);
  w.u32(kVersion);
  w.size(reports.size());
  for (const IslandReport& report : reports) {
    w.u32(report.island);
    w.u8(static_cast<std::uint8_t>(report.status));
    w.u8(static_cast<std::uint8_t>(report.stoppedBy));
    w.size(report.records.size());
    for (const GenerationRecord& g : report.records) put(w, g);
    w.size(report.emigrants.size());
    for (const Migrant& m : report.emigrants) put(w, m);
  }
  return w.take();
}

std::vector<IslandReport> decodeIslandReports(std::string_view bytes) {
  Reader r(bytes);
  if (r.u32() != kMagic) Reader::fail("not island reports");
  if (r.u32() != kVersion) Reader::fail("another version");
  std::vector<IslandReport> reports(r.count(14));
  for (IslandReport& report : reports) {
    report.island = r.u32();
    const std::uint8_t status = r.u8(), stoppedBy = r.u8();
    if (status > static_cast<std::uint8_t>(IslandStatus::Stopped)) Reader::fail("a status");
    if (stoppedBy > static_cast<std::uint8_t>(StopReason::MemoryLimit)) Reader::fail("a stop reason");
    report.status = static_cast<IslandStatus>(status);
    report.stoppedBy = static_cast<StopReason>(stoppedBy);
    report.records.resize(r.count(64));
    for (GenerationRecord& g : report.records) g = getRecord(r);
    report.emigrants.resize(r.count(16));
    for (Migrant& m : report.emigrants) m = getMigrant(r);
  }
  if (!r.done()) Reader::fail("bytes after the last report");
  return reports;
}

std::vector<IslandReport> decodeGatheredReports(const std::vector<std::string>& byProcess) {
  std::vector<IslandReport> all;
  for (const std::string& bytes : byProcess)
    for (IslandReport& r : decodeIslandReports(bytes)) all.push_back(std::move(r));
  std::sort(all.begin(), all.end(), [](const IslandReport& a, const IslandReport& b) { return a.island < b.island; });
  return all;
}

}  // namespace sbcorla
