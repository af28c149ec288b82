#include "sbcorla/experiment/csv_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace sbcorla {

namespace {

std::string readAll(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", file.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One line per row: line breaks inside cells become spaces (a row is always one line).
std::string joinRow(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    std::string cell = cells[i];
    for (char& c : cell)
      if (c == '\n' || c == '\r') c = ' ';
    if (i) line += ',';
    line += csvEscape(cell);
  }
  line += '\n';
  return line;
}

void writeAll(int fd, const std::string& text, const std::filesystem::path& file) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(fmt::format("{}: write failed: {}", file.string(), std::strerror(errno)));
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0)
    throw std::runtime_error(fmt::format("{}: fsync failed: {}", file.string(), std::strerror(errno)));
}

/// The complete lines of a text (the part after the last newline is not a line).
CsvTable parseTable(const std::string& text, const std::filesystem::path& file) {
  CsvTable t;
  std::size_t pos = 0, line = 0;
  while (true) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;
    ++line;
    std::string l = text.substr(pos, end - pos);
    pos = end + 1;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    std::vector<std::string> cells;
    try {
      cells = parseCsvLine(l);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("{}:{}: {}", file.string(), line, e.what()));
    }
    if (line == 1) {
      t.header = std::move(cells);
      continue;
    }
    if (cells.size() != t.header.size())
      throw std::runtime_error(
          fmt::format("{}:{}: {} cells where the header has {}", file.string(), line, cells.size(), t.header.size()));
    t.rows.push_back(std::move(cells));
  }
  return t;
}

}  // namespace

std::string csvEscape(const std::string& cell) {
  if (cell.find_first_of(",\"\n\r") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> parseCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false, wasQuoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        cell += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        cell += c;
    } else if (c == '"' && cell.empty() && !wasQuoted) {
      quoted = wasQuoted = true;
    } else if (c == ',') {
      cells.push_back(std::move(cell));
      cell.clear();
      wasQuoted = false;
    } else {
      cell += c;
    }
  }
  if (quoted) throw std::invalid_argument("unterminated quoted cell");
  cells.push_back(std::move(cell));
  return cells;
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw std::out_of_range("no column '" + name + "'");
}

CsvTable readCsv(const std::filesystem::path& file) { return parseTable(readAll(file), file); }

CsvLog::CsvLog(const std::filesystem::path& file, std::vector<std::string> header)
    : file_(file), header_(std::move(header)) {
  if (file_.has_parent_path()) std::filesystem::create_directories(file_.parent_path());
  const bool exists = std::filesystem::exists(file_) && std::filesystem::file_size(file_) > 0;
  if (exists) {
    const std::string text = readAll(file_);
    CsvTable t = parseTable(text, file_);
    const std::size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    if (t.header.empty()) {
      // Not even the header got written completely: start over.
      std::filesystem::resize_file(file_, 0);
      truncated_ = complete < text.size();
    } else {
      if (t.header != header_) {
        std::size_t i = 0;
        while (i < t.header.size() && i < header_.size() && t.header[i] == header_[i]) ++i;
        throw std::runtime_error(fmt::format(
            "{}: its columns differ from this version's at column {} ('{}' instead of '{}'): write to another file",
            file_.string(), i + 1, i < t.header.size() ? t.header[i] : "", i < header_.size() ? header_[i] : ""));
      }
      existing_ = std::move(t.rows);
      if (complete < text.size()) {
        std::filesystem::resize_file(file_, complete);
        truncated_ = true;
      }
    }
  }
  fd_ = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(fmt::format("{}: cannot open: {}", file_.string(), std::strerror(errno)));
  if (existing_.empty() && (!exists || std::filesystem::file_size(file_) == 0)) writeAll(fd_, joinRow(header_), file_);
}

CsvLog::~CsvLog() {
  if (fd_ >= 0) ::close(fd_);
}

void CsvLog::append(const std::vector<std::string>& cells) {
  if (cells.size() != header_.size())
    throw std::invalid_argument(fmt::format("CSV row of {} cells for {} columns", cells.size(), header_.size()));
  const std::string line = joinRow(cells);
  std::lock_guard lock(mutex_);
  writeAll(fd_, line, file_);
}

}  // namespace sbcorla
