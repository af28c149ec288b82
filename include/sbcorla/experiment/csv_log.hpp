#pragma once
/// @file csv_log.hpp
/// @brief An append-only CSV file with a header, written one flushed and fsync'ed row at a
/// time, so that a process killed at any moment loses at most the row being written. On
/// opening an existing file, its rows are read back (to resume a study) and a half-written
/// last line is cut off.

#include <cstddef>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace sbcorla {

/// @brief One cell, quoted when it holds a comma, a quote or a line break (RFC 4180).
/// CsvLog writes line breaks inside cells as spaces, so that every row is one line.
std::string csvEscape(const std::string& cell);
/// @brief One CSV line (without its newline) into cells; throws std::invalid_argument for
/// an unterminated quote.
std::vector<std::string> parseCsvLine(const std::string& line);

/// @brief A CSV file's header and complete rows (a last line without a newline is left out).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// @brief The index of a column; throws std::out_of_range when it is missing.
  [[nodiscard]] std::size_t column(const std::string& name) const;
};
/// @brief Reads a CSV file written by CsvLog; throws std::runtime_error naming the file and
/// line for a row whose cell count differs from the header's.
CsvTable readCsv(const std::filesystem::path& file);

class CsvLog {
 public:
  /// @brief Creates `file` (and its directory) with `header`, or opens it to append: its
  /// header must equal `header` (else std::runtime_error naming the first difference), and
  /// a half-written last line is truncated away.
  CsvLog(const std::filesystem::path& file, std::vector<std::string> header);
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  /// @brief The complete rows the file held when it was opened.
  [[nodiscard]] const std::vector<std::vector<std::string>>& existingRows() const { return existing_; }
  /// @brief Whether opening cut off a half-written last line.
  [[nodiscard]] bool truncatedPartialLine() const { return truncated_; }
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  /// @brief Appends one row (as many cells as the header), then flushes and fsyncs.
  /// Thread-safe.
  void append(const std::vector<std::string>& cells);

 private:
  std::filesystem::path file_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> existing_;
  bool truncated_ = false;
  int fd_ = -1;
  std::mutex mutex_;
};

}  // namespace sbcorla
